"""Records that differ only in their noise seed share one noise-free run
(synthetic.line_run), so the FE-line controls pay for each line simulation once."""

from __future__ import annotations

from generators import synthetic
from generators.synthetic import write_line_experiment


def test_a_cached_run_gives_the_record_a_fresh_run_gives(tmp_path, monkeypatch):
    """Same bytes with and without the cache, and a cache hit simulates nothing."""
    fresh = write_line_experiment((), 4000, tmp_path / "a", tmp_path / "a", "r", (200.0,))
    cache = tmp_path / "runs"
    first = write_line_experiment(
        (), 4000, tmp_path / "b", tmp_path / "b", "r", (200.0,), cache=cache
    )

    def no_run(*args, **kwargs):
        raise AssertionError("a cached run was simulated again")

    monkeypatch.setattr(synthetic, "simulate", no_run)
    again = write_line_experiment(
        (), 4001, tmp_path / "c", tmp_path / "c", "r", (200.0,), cache=cache
    )
    name = "r_200kmh.csv"
    assert (first.parent / name).read_bytes() == (fresh.parent / name).read_bytes()
    # another noise seed on the shared run: a different record of the same line
    assert (again.parent / name).read_bytes() != (fresh.parent / name).read_bytes()
