"""The residual figure of a record with several channels ."""

from __future__ import annotations

import numpy as np

from panto_doe.discrepancy.outputs import break_at_restarts, fingerprint_figure


def test_concatenated_channels_are_plotted_as_separate_lines(tmp_path):
    t = np.concatenate([np.linspace(1.0, 3.0, 5), np.linspace(0.8, 2.5, 4)])
    y = np.arange(t.size, dtype=float)
    t_plot, y_plot = break_at_restarts(t, y)
    gap = np.flatnonzero(np.isnan(t_plot))
    assert gap.tolist() == [5] and np.isnan(y_plot[5])  # one break, where time starts again
    assert np.array_equal(np.delete(y_plot, gap), y)  # nothing else changed
    assert break_at_restarts(t[:5], y[:5])[0].size == 5  # one channel: no break
    assert fingerprint_figure(t, y, 0.1 * y, "N", tmp_path / "f.png").stat().st_size > 0
