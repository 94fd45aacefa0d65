"""``panto-doe``: the command line of panto_doe, a thin layer over :mod:`panto_doe.study`.

Exit codes
----------
0  success
1  the study ran but some runs failed or timed out (results and report are partial; the
   report lists the failed runs), or the one run of ``simulate`` failed
2  bad input: a study file, table, option or folder that cannot be used (the message names
   file, line, field, value and what is allowed)
3  the execution environment failed (a worker could not start, a Dask scheduler is not
   reachable, a file could not be written)
4  internal error (a bug: the traceback is printed)
130 interrupted (Ctrl-C); rerun the same command to finish, finished runs are kept
"""

from __future__ import annotations

import argparse
import gc
import os
import sys
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import panto_doe
from panto_doe.doe.executors.common import WorkerSetupError
from panto_doe.errors import InputError
from panto_doe.io import output_folder
from panto_doe.resources import DEFAULT_PARAMETER_SET, resolve_experiment
from panto_doe.study.tools import DEFAULT_FIGURE, FIGURE_FORMATS

if TYPE_CHECKING:
    from panto_doe.study import RunSummary

EXIT_OK = 0
EXIT_RUNS_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_ENVIRONMENT = 3
EXIT_INTERNAL = 4
EXIT_INTERRUPTED = 130

#: Examples of each subcommand, shown by its --help; the first of each also by ``--help``.
EXAMPLES: dict[str, tuple[str, ...]] = {
    "run": (
        "panto-doe run studies/larsson_drugge_table3.yaml    # a study file",
        "panto-doe run larsson_drugge_table3                 # a shipped study, by name",
        "panto-doe run studies/speed_sweep_fig8.yaml --out results/fig8 --workers 2",
        "panto-doe run larsson_drugge_table3 --set head_suspension.preload_N=12 --out results/p12",
        "panto-doe run larsson_drugge_table3 --backend dask --scheduler tcp://127.0.0.1:8786",
    ),
    "validate": ("panto-doe validate studies/screening_fractional.yaml",),
    "design": ("panto-doe design studies/ccd_C_F_220kmh.yaml --out results/ccd",),
    "report": ("panto-doe report results/larsson_drugge_table3",),
    "simulate": (
        "panto-doe simulate --speed 220 --out results/one_run",
        "panto-doe simulate --param-set corrected_model.yaml --set head_suspension.friction_N=0.5"
        " \\\n      --speed 200 --figure png --out results/corrected",
    ),
    "analyze": (
        "panto-doe analyze lab.csv --factors A,B,C --response y --out results/lab",
        "panto-doe analyze lab.csv --factors A,wear --levels wear=new,worn --response y --out lab",
        "panto-doe analyze results/sobol/design.csv --response y --out results/sobol_y",
    ),
    "en50318": ("panto-doe en50318 --out results/en50318",),
    "compare": (
        "panto-doe compare results/larsson_drugge_table3 results/larsson_drugge_table3_fe "
        "--out results/cmp",
    ),
    "discrepancy": (
        "panto-doe discrepancy free_decay_friction --out results/decay   # a shipped example",
        "panto-doe discrepancy data/experiments/free_decay_friction.yaml --out results/decay",
    ),
    "list": (
        "panto-doe list studies",
        "panto-doe list parameters                            # the default parameter set",
        "panto-doe list parameters larsson_drugge_table1_fe",
        "panto-doe list effects                               # for an experiment's candidates:",
    ),
}

EXIT_CODES = """\
exit codes:
  0 ok · 1 some runs failed or timed out (partial results) · 2 bad input ·
  3 execution environment failed · 4 internal error · 130 interrupted (rerun to resume)
"""


def epilog(command: str | None = None) -> str:
    """The text after a --help: the examples of ``command`` (of every command when None,
    one each) and the exit codes."""
    lines = [e for e in EXAMPLES[command]] if command else [e[0] for e in EXAMPLES.values()]
    return "examples:\n" + "".join(f"  {line}\n" for line in lines) + "\n" + EXIT_CODES


#: What ``panto-doe list`` lists.
LISTS = (
    "studies",
    "parameter-sets",
    "experiments",
    "effects",
    "designs",
    "responses",
    "parameters",
)

STUDY_HELP = "study YAML file, or the name of a shipped study (e.g. larsson_drugge_table3)"


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as bad input (exit code 2) without a traceback."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be ≥ 1: {value}")
    return value


def _positive_float(text: str) -> float:
    value = _finite_float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be a finite number > 0: {text}")
    return value


def _nonnegative_float(text: str) -> float:
    value = _finite_float(text)
    if not value >= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0: {text}")
    return value


def _finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not -float("inf") < value < float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number: {text}")
    return value


def _factor_list(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise argparse.ArgumentTypeError("give factor names separated by commas, e.g. A,B,C")
    return names


def _text_levels(text: str) -> tuple[str, tuple[str, str]]:
    """``--levels FACTOR=LOW,HIGH`` → (factor, (low, high))."""
    name, sep, levels = text.partition("=")
    parts = [p.strip() for p in levels.split(",")]
    if not sep or not name.strip() or len(parts) != 2 or not all(parts) or parts[0] == parts[1]:
        raise argparse.ArgumentTypeError(
            f"expected FACTOR=LOW,HIGH with two different levels, e.g. wear=new,worn: {text!r}"
        )
    return name.strip(), (parts[0], parts[1])


def _folder_options(sub: argparse.ArgumentParser) -> None:
    sub.add_argument(
        "--wait",
        action="store_true",
        help="if another panto-doe command is writing the results folder, wait for it to "
        "end (default: exit 2 at once, naming it)",
    )
    sub.add_argument(
        "--force",
        action="store_true",
        help="use a results folder of another study: first delete that study's files "
        "(only files panto-doe writes)",
    )


def _version_text() -> str:
    """``panto-doe --version``: the package version, and Exudyn's without importing it."""
    # deferred: importlib.metadata and the look-up, paid only on --version
    import importlib.metadata

    try:
        exudyn = importlib.metadata.version("exudyn")
    except importlib.metadata.PackageNotFoundError:
        exudyn = "not installed"
    return f"panto-doe {panto_doe.__version__} (exudyn {exudyn})"


class _VersionAction(argparse.Action):
    """``--version``: print :func:`_version_text` and exit 0; the text is made only when the
    option is given (argparse's own version action needs it when the parser is built)."""

    def __init__(self, option_strings: Sequence[str], dest: str, **kwargs: object) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, *args: object) -> None:
        print(_version_text())
        parser.exit()


def _model_options(sub: argparse.ArgumentParser) -> None:
    """``--param-set`` and ``--set`` of the study commands (the study file is not edited)."""
    sub.add_argument(
        "--param-set",
        metavar="NAME|FILE",
        help="parameter-set name or YAML path replacing the study's model.parameter_set",
    )
    sub.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="PATH=VALUE",
        dest="assignments",
        help="override a model parameter (repeatable; wins over the study's model.overrides)",
    )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``panto-doe``."""

    parser = _Parser(
        prog="panto-doe",
        description="Pantograph–catenary simulation (Exudyn) and design of experiments on "
        "head-suspension wear: study files in, results folder and HTML report out.",
        epilog=epilog(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--quiet", "-q", action="store_true", help="no progress bar or summary")
    parser.add_argument("--version", action=_VersionAction, help="show the version and exit")
    commands = parser.add_subparsers(
        dest="command", required=True, metavar="COMMAND", parser_class=_Parser
    )

    def command(name: str, help_text: str) -> argparse.ArgumentParser:
        """The subparser of ``name``, its handler (:data:`HANDLERS`) set as ``func``."""
        sub = commands.add_parser(
            name,
            help=help_text,
            description=help_text,
            epilog=epilog(name),
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        sub.add_argument(
            "--quiet",
            "-q",
            action="store_true",
            default=argparse.SUPPRESS,
            help="no progress bar or summary",
        )
        sub.set_defaults(func=HANDLERS[name])
        return sub

    run = command("run", "design → runs → analysis → report for a study file")
    run.add_argument("study", help=STUDY_HELP)
    run.add_argument("--out", help="results folder (default: the study's output, results/NAME)")
    run.add_argument(
        "--backend",
        choices=("local", "serial", "dask"),
        help="where runs execute (default: the study's execution.backend)",
    )
    run.add_argument("--workers", type=_positive_int, help="parallel worker processes")
    run.add_argument("--scheduler", help="Dask scheduler address, e.g. tcp://127.0.0.1:8786")
    run.add_argument(
        "--retry-failed", action="store_true", help="run cached failed or timed-out runs again"
    )
    _model_options(run)
    _folder_options(run)

    validate = command("validate", "check a study file and its design (no runs)")
    validate.add_argument("study", help=STUDY_HELP)
    _model_options(validate)

    design = command(
        "design",
        "print the design (first rows, run count; resolution and alias structure to "
        "3-factor words for a fraction) and write design.csv and study.lock.yaml (no runs)",
    )
    design.add_argument("study", help=STUDY_HELP)
    design.add_argument("--out", help="results folder (default: the study's output)")
    _model_options(design)
    _folder_options(design)

    report = command("report", "rebuild report.html from a results folder alone")
    report.add_argument("results", help="results folder written by 'panto-doe run'")

    simulate = command(
        "simulate",
        "one run: timeseries.csv and metrics.json (and a contact-force figure with --figure)",
    )
    simulate.add_argument(
        "--param-set",
        default=DEFAULT_PARAMETER_SET,
        help=f"parameter-set name or YAML path (default {DEFAULT_PARAMETER_SET})",
    )
    simulate.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="PATH=VALUE",
        dest="assignments",
        help="override a parameter (repeatable)",
    )
    simulate.add_argument(
        "--speed", type=_positive_float, required=True, metavar="KMH", help="train speed in km/h"
    )
    simulate.add_argument("--spans", type=_positive_int, help="number of spans (model default 12)")
    simulate.add_argument(
        "--eval-spans",
        type=int,
        nargs=2,
        metavar=("FIRST", "LAST"),
        help="[FIRST, LAST) spans evaluated (default: the two middle spans, 5 7 of 12); the run "
        "ends after the window (give LAST = the spans to run the whole line)",
    )
    simulate.add_argument(
        "--time-step",
        type=_positive_float,
        metavar="S",
        help="solver step in s (default: the step verified for the line and the band)",
    )
    simulate.add_argument(
        "--lowpass-hz",
        type=_nonnegative_float,
        metavar="HZ",
        help="low-pass corner of the contact force the statistics read (default 20; 0: unfiltered)",
    )
    simulate.add_argument(
        "--figure",
        choices=tuple(FIGURE_FORMATS),
        default=DEFAULT_FIGURE,
        help=f"write the contact-force figure as png, svg or both (default {DEFAULT_FIGURE}: "
        "drawing it costs twice the CPU of the rest of the command besides the simulation)",
    )
    simulate.add_argument("--out", required=True, help="output folder")

    analyze = command(
        "analyze",
        "analyse any two-level design table (effects, verdicts, Lenth, ANOVA, plots) and write "
        "report.html; factor columns numeric or two text levels (low first with --levels, "
        "else alphabetical); a sobol or morris design.csv beside its study.lock.yaml "
        "(panto-doe design) with a response column added: its Sobol' indices or Morris "
        "screening",
    )
    analyze.add_argument("table", help="CSV with one row per run")
    analyze.add_argument(
        "--factors",
        type=_factor_list,
        help="e.g. A,B,C (none for a sobol or morris sample: read from its study.lock.yaml)",
    )
    analyze.add_argument("--response", required=True, help="response column")
    analyze.add_argument(
        "--levels",
        type=_text_levels,
        action="append",
        default=[],
        metavar="FACTOR=LOW,HIGH",
        help="the low and high level of a factor given as text, e.g. wear=new,worn "
        "(repeatable; default alphabetical order, the first is low)",
    )
    analyze.add_argument("--out", required=True, help="output folder")

    en50318 = command("en50318", "the EN 50318:2002 reference model against its ranges")
    en50318.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="PATH=VALUE",
        dest="assignments",
        help="override a parameter of the reference set (repeatable)",
    )
    en50318.add_argument("--out", required=True, help="output folder")

    compare = command(
        "compare",
        "two results folders side by side (effects with verdicts, ANOVA, key numbers, where "
        "they differ; with the paper's Table 3 when both are Table 3 studies); one or more "
        "than two Table 3 folders: the paper's Table 3 beside each",
    )
    compare.add_argument(
        "folders",
        nargs="+",
        metavar="[LABEL=]FOLDER",
        help="e.g. results/t3 results/t3_fe, or lumped=results/t3 fe=results/t3_fe "
        "(default label: the folder's name)",
    )
    compare.add_argument("--out", required=True, help="output folder")

    discrepancy = command("discrepancy", "find, name and add the effect the model misses")
    discrepancy.add_argument(
        "experiment", help="experiment YAML file, or the name of a shipped example experiment"
    )
    discrepancy.add_argument("--out", required=True, help="output folder")
    discrepancy.add_argument(
        "--no-intervals",
        dest="intervals",
        action="store_false",
        help="skip the 95 %% intervals and correlations of the fitted parameters",
    )

    listing = command(
        "list",
        "what is shipped and what a study or experiment file may name: studies, "
        "parameter-sets, experiments, effects (an experiment's candidates:), designs, "
        "responses, parameters [SET] (every dotted path with unit, value and source)",
    )
    listing.add_argument("what", choices=LISTS, help="what to list")
    listing.add_argument(
        "set",
        nargs="?",
        metavar="SET",
        help=f"for parameters: a parameter-set name or YAML path (default {DEFAULT_PARAMETER_SET})",
    )
    return parser


def _say(quiet: bool, text: str) -> None:
    if not quiet:
        print(text)


def _failed_line(summary: RunSummary, args: argparse.Namespace) -> str:
    """The end-of-run line for failed runs: which, which came from the cache, how to retry."""
    failed, cached = summary.failed, summary.failed_cached
    line = f"panto-doe: {len(failed)} run(s) failed or timed out: " + ", ".join(failed)
    again = f"panto-doe run {args.study}" + (f" --out {args.out}" if args.out else "")
    if cached:
        line += (
            f"\n  {len(cached)} of them reported from the cache of an earlier run, not run "
            f"again ({', '.join(cached)})."
        )
    if args.retry_failed:
        return line + "\n  They failed again with --retry-failed; see the errors in the report."
    return line + (
        "\n  Failed and timed-out runs are cached and reported as they were; after fixing the "
        "cause (e.g. raising execution.timeout_s), run them again with:\n    "
        f"{again} --retry-failed"
    )


def _simulate(args: argparse.Namespace) -> int:
    """``panto-doe simulate``: exit 0, or 1 when the solver fails on valid inputs."""
    quiet = bool(args.quiet)
    # deferred: the model and study tools load after parsing: --help answers at once, and
    # simulate loads none of the study machinery (tests/cli/test_quiet_processes.py)
    from panto_doe.model.simulate import SimulationError
    from panto_doe.study import tools

    overrides = tools.parse_assignments(args.assignments)
    try:
        out_dir, result = tools.simulate_to_folder(
            args.out,
            speed_kmh=args.speed,
            parameter_set=args.param_set,
            overrides=overrides,
            n_spans=args.spans,
            eval_spans=args.eval_spans,
            time_step_s=args.time_step,
            lowpass_hz=args.lowpass_hz,
            figure=args.figure,
        )
    except SimulationError as error:
        print(f"panto-doe: the run failed: {error}", file=sys.stderr)
        return EXIT_RUNS_FAILED
    figures = [f"contact_force.{fmt}" for fmt in tools.FIGURE_FORMATS[args.figure]]
    hint = "" if figures else " (--figure png also draws the contact force)"
    written = ", ".join([tools.TIMESERIES_FILE, tools.METRICS_FILE, *figures])
    total, band = result.metrics["total"], result.band
    _say(
        quiet,
        f"F_m {total['mean_N']:.1f} N, σ {total['std_N']:.1f} N ({band['band']}, step "
        f"{band['time_step_s']:g} s)",
    )
    _say(quiet, result.cost_words)
    _say(quiet, f"{written} written to {out_dir}{hint}")
    return EXIT_OK


def _print_rows(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> None:
    """Rows as aligned columns under ``header`` (the last column unpadded)."""
    widths = [max(len(r[i]) for r in (header, *rows)) for i in range(len(header) - 1)]
    for row in (header, *rows):
        cells = [cell.ljust(width) for cell, width in zip(row, widths, strict=False)]
        print("  ".join([*cells, row[-1]]).rstrip())


def _list(args: argparse.Namespace) -> int:
    """``panto-doe list WHAT [SET]``: one listing on stdout."""
    if args.what == "effects" and args.set is None:
        # deferred: the discrepancy package loads the model (Exudyn) and scipy.signal
        from panto_doe.discrepancy.candidates import effect_rows

        header, rows = effect_rows()
    else:
        # deferred: the study package loads after parsing: --help answers at once
        from panto_doe.study.catalogue import listing

        header, rows = listing(args.what, args.set)
    _print_rows(header, rows)
    return EXIT_OK


def _compare_labels(items: Sequence[str]) -> dict[str, Path]:
    """``[LABEL=]FOLDER`` arguments → label → folder (default label: the folder's name)."""
    folders: dict[str, Path] = {}
    for item in items:
        label, sep, folder = item.partition("=")
        if not sep:
            label, folder = Path(item).name or item, item
        if not label or not folder or label in folders:
            raise InputError(
                "expected [LABEL=]FOLDER with distinct labels",
                field="folders",
                value=item,
                allowed="e.g. results/larsson_drugge_table3 or fe=results/larsson_drugge_table3_fe",
            )
        folders[label] = Path(folder)
    return folders


def _compare(args: argparse.Namespace) -> int:
    """``panto-doe compare``: print what differs and where the report is."""
    quiet = bool(args.quiet)
    # deferred: the study package loads after parsing: --help answers at once
    from panto_doe.study.side_by_side import compare

    result = compare(_compare_labels(args.folders), Path(args.out))
    two = result.get("side_by_side") or {}
    for response, item in two.items():
        if isinstance(item, dict) and "mean" in item:
            line = f"{response}: mean " + ", ".join(f"{k} {v:.4g}" for k, v in item["mean"].items())
            if "sign_flips" in item:
                line += f"; signs differ: {', '.join(item['sign_flips']) or 'none'}"
                line += f"; verdicts differ: {', '.join(item['verdict_changes']) or 'none'}"
            if "per_run" in item:
                line += f"; per run r = {item['per_run']['pearson_r']:.3f}"
            _say(quiet, line)
    for label, s in (result.get("table3") or {}).items():
        _say(
            quiet,
            f"{label} against the paper's Table 3: r = {s['pearson_r']:.3f}, rho = "
            f"{s['spearman_rho']:.3f}, signs flipped: {', '.join(s['signs_flipped']) or 'none'}",
        )
    _say(quiet, f"comparison written to {Path(args.out) / 'report.html'}")
    return EXIT_OK


def _model_changes(args: argparse.Namespace) -> dict[str, object]:
    """``--param-set`` / ``--set`` of a study command as keyword arguments of the pipeline."""
    # deferred: the study package loads after parsing: --help answers at once
    from panto_doe import study

    return {
        "parameter_set": args.param_set,
        "overrides": study.parse_assignments(args.assignments),
    }


#: Commands whose --out folder is held here for the whole command; ``simulate`` and
#: ``analyze`` hold theirs once their inputs are checked, ``run`` and ``design`` once the
#: study is read (the owner file, :mod:`panto_doe.study.owner`).
HELD_HERE = ("en50318", "compare", "discrepancy")


def _dispatch(args: argparse.Namespace) -> int:
    """Run the command (``args.func``, set by its subparser); a command of
    :data:`HELD_HERE` holds its --out folder for its whole run: another command writing
    there is refused at once."""
    if args.command not in HELD_HERE:
        return args.func(args)
    from panto_doe.study.owner import hold_output  # deferred: stdlib only, after parsing

    with hold_output(args.out, args.command):
        return args.func(args)


def _run(args: argparse.Namespace) -> int:
    """``panto-doe run``: exit 0, or 1 when some runs failed or timed out."""
    # deferred: the study package loads after parsing: --help answers at once
    from panto_doe import study

    quiet = bool(args.quiet)
    summary = study.run(
        args.study,
        args.out,
        backend=args.backend,
        workers=args.workers,
        scheduler=args.scheduler,
        retry_failed=args.retry_failed,
        quiet=quiet,
        wait=args.wait,
        force=args.force,
        **_model_changes(args),
    )
    # deferred: the report loads matplotlib
    from panto_doe.report import key_line

    _say(quiet, key_line(summary.out_dir))
    _say(
        quiet,
        f"{summary.n_runs - len(summary.failed)} of {summary.n_runs} runs ok; "
        f"results in {summary.out_dir}; report {summary.report}",
    )
    if summary.failed:
        print(_failed_line(summary, args), file=sys.stderr)
        return EXIT_RUNS_FAILED
    return EXIT_OK


def _validate(args: argparse.Namespace) -> int:
    """``panto-doe validate``: the study and its design checked, one line."""
    # deferred: the study package loads after parsing: --help answers at once
    from panto_doe import study

    loaded, table = study.validate(args.study, **_model_changes(args))
    _say(
        bool(args.quiet),
        f"{args.study}: ok — study {loaded.study.name}, design "
        f"{loaded.study.design.type}, {len(loaded.study.factors)} factor(s), "
        f"{len(table.natural)} run(s), responses {', '.join(loaded.study.responses)}",
    )
    return EXIT_OK


def _design(args: argparse.Namespace) -> int:
    """``panto-doe design``: the design printed and written, no runs."""
    # deferred: the study package loads after parsing: --help answers at once
    from panto_doe import study
    from panto_doe.study.design_text import design_text

    quiet = bool(args.quiet)
    out_dir = study.design(
        args.study,
        args.out,
        wait=args.wait,
        force=args.force,
        announce=lambda *design: _say(quiet, design_text(*design)),
        **_model_changes(args),
    )
    _say(quiet, f"design written to {out_dir / 'design.csv'}")
    return EXIT_OK


def _report(args: argparse.Namespace) -> int:
    """``panto-doe report``: report.html rebuilt from the folder."""
    # deferred: the study package loads after parsing: --help answers at once
    from panto_doe import study

    _say(bool(args.quiet), f"report written to {study.report(args.results)}")
    return EXIT_OK


def _en50318(args: argparse.Namespace) -> int:
    """``panto-doe en50318``: exit 0 when every value is inside its range, else 1."""
    # deferred: the study package loads after parsing: --help answers at once
    from panto_doe import study
    from panto_doe.model.simulate import SimulationError
    from panto_doe.study.en50318 import validate_reference

    try:
        result = validate_reference(args.out, study.parse_assignments(args.assignments))
    except SimulationError as error:
        print(f"panto-doe: the run failed: {error}", file=sys.stderr)
        return EXIT_RUNS_FAILED
    outside = result.rows[~result.rows["inside"]]
    for speed, cost in result.run_costs.items():
        _say(bool(args.quiet), f"{speed:g} km/h: {cost}")
    _say(bool(args.quiet), result.summary())
    for row in outside.itertuples():
        print(
            f"panto-doe: outside: {row.speed_kmh} km/h {row.quantity} = {row.value:.4g} "
            f"(range {row.low}..{row.high})",
            file=sys.stderr,
        )
    return EXIT_OK if result.passed else EXIT_RUNS_FAILED


def _analyze(args: argparse.Namespace) -> int:
    """``panto-doe analyze``: the analysis of a table written."""
    # deferred: the study package loads after parsing: --help answers at once
    from panto_doe import study

    out_dir = study.analyze(
        args.table, args.factors, args.response, args.out, dict(args.levels) or None
    )
    _say(bool(args.quiet), f"analysis written to {out_dir}")
    return EXIT_OK


def _discrepancy(args: argparse.Namespace) -> int:
    """``panto-doe discrepancy``: the workflow (:func:`panto_doe.discrepancy.run_discrepancy`)
    on an experiment file or a shipped example's name (``free_decay_friction``); the verdict
    and the gap before and after, in lines."""
    from panto_doe.discrepancy import run_discrepancy  # deferred: loads the model (Exudyn)

    quiet = bool(args.quiet)
    summary = run_discrepancy(
        resolve_experiment(args.experiment), output_folder(args.out), intervals=args.intervals
    )
    named = summary.get("named_effect")
    _say(
        quiet,
        f"verdict {summary.get('verdict')}"
        + (f": {named}" if named else "")
        + f"; gap (nrmse, noise floor removed) {summary['gap_before']:.4g} → "
        f"{summary['gap_after']:.4g}, raw nrmse {summary['gap_before_raw']:.4g} → "
        f"{summary['gap_after_raw']:.4g}; results in {args.out}",
    )
    if summary.get("parameters"):
        from panto_doe.discrepancy.outputs import interval_text  # deferred: matplotlib

        units = summary.get("parameter_units", {})
        for entry in summary["parameters"]:
            if entry["role"] != "nuisance":  # sensor bias, initial state: in the report
                _say(quiet, f"  {entry['role']}: {interval_text(entry, units)}")
    if summary.get("validation_gap"):
        v = summary["validation_gap"]
        _say(
            quiet,
            f"held-out record: gap {v['before']:.4g} → {v['after']:.4g}, raw "
            f"{v['before_raw']:.4g} → {v['after_raw']:.4g}, RMS {v['rms_before']:.4g} → "
            f"{v['rms_after']:.4g} {v['unit']}",
        )
    if summary.get("verdict") == "unexplained":
        for note in summary.get("notes", []):
            _say(quiet, f"  {note}")
    return EXIT_OK


#: The handler of each command: ``handler(args) -> exit code``.
HANDLERS: dict[str, Callable[[argparse.Namespace], int]] = {
    "run": _run,
    "validate": _validate,
    "design": _design,
    "report": _report,
    "simulate": _simulate,
    "analyze": _analyze,
    "en50318": _en50318,
    "compare": _compare,
    "discrepancy": _discrepancy,
    "list": _list,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``panto-doe`` with ``argv`` (default ``sys.argv[1:]``); return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:  # --help, --version or a usage error (exit code 2)
        return stop.code if isinstance(stop.code, int) else EXIT_OK
    try:
        return _dispatch(args)
    except InputError as error:
        print(f"panto-doe: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except WorkerSetupError as error:
        print(f"panto-doe: the runs could not start: {error}", file=sys.stderr)
        return EXIT_ENVIRONMENT
    except BrokenPipeError:  # the reader of stdout has gone (panto-doe list ... | head)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except OSError as error:
        print(f"panto-doe: {error.strerror or error}: {error.filename or ''}", file=sys.stderr)
        return EXIT_ENVIRONMENT
    except KeyboardInterrupt:
        print(
            "panto-doe: interrupted; rerun the same command to finish (finished runs are kept)",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    except Exception:  # a bug: show where, with the code that says so
        traceback.print_exc()
        print(
            "panto-doe: internal error (a bug; please report it with the traceback above)",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


def console_main() -> int:
    """The ``panto-doe`` executable: :func:`main`, then a quick exit of the process.

    ``gc.freeze()`` moves every object to the collector's permanent generation, so that the
    interpreter's collections at shutdown skip them: they freed nothing the operating
    system does not free anyway (their cost: ``benchmarks/bench_command.py``). Only here,
    never in :func:`main`, which tests and scripts call in a process that goes on.
    """
    code = main()
    gc.freeze()
    return code


if __name__ == "__main__":
    sys.exit(console_main())
