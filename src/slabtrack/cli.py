"""Command line: ``slabtrack run``, ``slabtrack config show`` (thin layer over the API).

One rule for the exit status, whatever the command:

* 0 - done;
* 2 - anything the user can fix in the input: configuration, study file,
  options, outputs that cannot be written where asked (checked before the run);
* 1 - a run that failed (diverged, a failed case, a worker or scheduler fault,
  an output that could not be written after the run: its results are then
  saved to a fallback file whose name is printed);
* 128 + N - ended by signal N: 130 for SIGINT (Ctrl-C), 143 for SIGTERM,
  129 for SIGHUP; the steps or cases computed until then are saved as for
  Ctrl-C.

Expected errors print one or a few lines on stderr and no traceback;
``--debug`` adds the traceback and keeps the exit status.
"""

from __future__ import annotations

import math
import signal
import sys
import time
import warnings
from pathlib import Path
from typing import Annotated

import typer
import typer.core
from rich.console import Console
from rich.markup import escape
from rich.table import Table

# Start-up: this module imports typer and rich only; each command imports what it
# needs (pydantic with the configuration, numba and xarray with the solver), so that
# ``slabtrack --help`` and the error messages come without the numerical libraries.
# Help texts are rich markup: a unit in brackets is written ``\\[m]``, or it vanishes.


class _FlagsWithoutPlaceholder:
    """Help without a ``<bool>`` type placeholder after flags (typer's rich help has one).

    A flag (``--force``, ``--help``) takes no value, so its type column stays empty.
    """

    def get_params(self, ctx):  # noqa: ANN001, ANN201 - click's signature
        params = super().get_params(ctx)
        for param in params:
            if getattr(param, "is_flag", False) and param.metavar is None:
                param.metavar = ""
        return params


class _Command(_FlagsWithoutPlaceholder, typer.core.TyperCommand):
    """A command whose flags show no type placeholder in ``--help``."""


class _Group(_FlagsWithoutPlaceholder, typer.core.TyperGroup):
    """A command group whose flags show no type placeholder in ``--help``."""


app = typer.Typer(
    cls=_Group,
    add_completion=False,
    no_args_is_help=False,
    help="Coupled vehicle - floating slab track dynamics (FEM, Newmark, Hertz contact).",
    pretty_exceptions_enable=False,
)
config_app = typer.Typer(cls=_Group, help="Show configurations.", add_completion=False)
app.add_typer(config_app, name="config")

out = Console(soft_wrap=True)
err = Console(stderr=True, soft_wrap=True)

BAD_INPUT, FAILED = 2, 1
_state: dict = {"debug": False, "signal": None, "defer": False}


class Terminated(KeyboardInterrupt):
    """Raised in the main thread on SIGTERM or SIGHUP: the work stops as for Ctrl-C."""


def _on_signal(signum: int, frame: object) -> None:
    _state["signal"] = signum
    if _state["defer"]:  # saving results: finish, then exit with the signal's status
        return
    raise KeyboardInterrupt if signum == signal.SIGINT else Terminated(signum)


def _signal_code(default: int = 130) -> int:
    """Exit status for the signal received: 128 + its number (130 when none recorded)."""
    return default if _state["signal"] is None else 128 + int(_state["signal"])


def _signal_name() -> str:
    signum = _state["signal"] or signal.SIGINT
    if signum == signal.SIGINT:
        return "interrupted"
    return f"terminated by {signal.Signals(signum).name}"


class _Deferred:
    """Signals received inside the block are held until it ends (outputs saved whole)."""

    def __enter__(self) -> None:
        self.before = _state["defer"]
        _state["defer"] = True

    def __exit__(self, *exc: object) -> None:
        _state["defer"] = self.before


class CliError(Exception):
    """An expected error: message for the user and the exit status."""

    def __init__(self, message: str, code: int = BAD_INPUT):
        super().__init__(message)
        self.code = code


@app.callback()
def _main(
    debug: Annotated[bool, typer.Option("--debug", help="Show tracebacks.")] = False,
) -> None:
    _state["debug"] = debug


def _load(config: Path | None, preset: str | None, assignments: list[str]):  # noqa: ANN202
    from .config import load_config, parse_assignment

    overrides = dict(parse_assignment(a) for a in assignments)
    return load_config(config, preset=preset, overrides=overrides)


def _check_output(path: Path | None, force: bool, flag: str = "--out",
                  suffixes: tuple[str, ...] | None = None, size: float = 0.0) -> None:  # fmt: skip
    from .outputs import check_output

    check_output(path, flag=flag, force=force, suffixes=suffixes, expected_bytes=size)


def _check_run_outputs(cfg, out_file: Path | None, plot: Path | None, force: bool) -> None:  # noqa: ANN001
    """Every output of ``run`` checked before the run; stale temporaries removed."""
    from .outputs import RUN_SUFFIXES, expected_netcdf_bytes, remove_stale_temporaries

    if out_file is not None and plot is not None and out_file.resolve() == plot.resolve():
        raise CliError(f"--out and --plot name the same file {out_file}")
    size = expected_netcdf_bytes(cfg)
    _check_output(out_file, force, "--out", RUN_SUFFIXES["--out"], size)
    _check_output(plot, force, "--plot", RUN_SUFFIXES["--plot"], 2**20)
    for path in (out_file, plot):
        if path is not None:
            remove_stale_temporaries(path.parent or Path("."), path.suffix)


def _save_run(result, cfg, out_file: Path | None, plot: Path | None, force: bool):  # noqa: ANN001, ANN202
    """Write the outputs of a finished run; never lose it.

    An output that cannot be written is reported, and the results go to a fallback
    file (``slabtrack-<status>-<digest>.nc``, never replacing an earlier one).
    Returns the NetCDF path (or None) and the status for the failures (0: none).
    """
    from .outputs import (
        OutputExistsError,
        atomic_write,
        fallback_folders,
        save_fallback,
        write_netcdf,
    )

    def write_nc(tmp: Path) -> None:
        write_netcdf(result.dataset, tmp)

    stem = f"slabtrack-{result.status}-{cfg.digest()[:8]}"
    saved, problems, code = None, [], 0
    with _Deferred():
        if out_file is not None:
            try:
                saved = result.to_netcdf(out_file, force=force)
                out.print(f"results written to {saved}", markup=False)
            except Exception as exc:  # noqa: BLE001 - saved elsewhere below
                problems.append(f"--out {out_file}: {_reason(exc)}")
                code = max(code, BAD_INPUT if isinstance(exc, OutputExistsError) else FAILED)
        if plot is not None:
            try:
                atomic_write(plot, result.plot, force=force, flag="--plot")
                out.print(f"figure written to {plot}", markup=False)
            except Exception as exc:  # noqa: BLE001 - the results are kept below
                problems.append(f"--plot {plot}: {_reason(exc)}")
                code = max(code, BAD_INPUT if isinstance(exc, OutputExistsError) else FAILED)
        if saved is None and (problems or not result.success):
            folders = fallback_folders(out_file.parent if out_file is not None else None)
            try:
                saved = save_fallback(write_nc, stem, ".nc", folders)
            except OSError as exc:
                problems.append(f"the results {exc}")
                code = FAILED
            else:
                out.print(f"results written to {saved}", markup=False)
    for problem in problems:
        err.print(f"error: {problem}", markup=False, highlight=False)
    if problems and saved is not None:
        err.print(f"the run's results are saved in {saved}", markup=False, highlight=False)
    return saved, (FAILED if problems and saved is None else code)


def _reason(exc: BaseException) -> str:
    from .outputs import OutputError

    if isinstance(exc, OutputError):
        return exc.problem
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__


ConfigArgument = Annotated[Path | None, typer.Argument(help="TOML configuration file.")]
PresetOption = Annotated[
    str | None, typer.Option("--preset", "-p", help="paper (default) or hussein-hunt-2006.")
]
SetOption = Annotated[
    list[str] | None,
    typer.Option("--set", "-s", help="Override a value: dotted.key=value (repeatable)."),
]
ForceOption = Annotated[bool, typer.Option("--force", help="Overwrite existing outputs.")]
QuietOption = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")]
"""The options several commands share, declared once."""


@app.command("run", cls=_Command)
def run_command(
    config: ConfigArgument = None,
    preset: PresetOption = None,
    assignments: SetOption = None,
    out_file: Annotated[
        Path | None, typer.Option("--out", "-o", help="Write NetCDF here.")
    ] = None,
    plot: Annotated[Path | None, typer.Option("--plot", help="Write the figure here.")] = None,
    force: ForceOption = False,
    quiet: QuietOption = False,
) -> None:
    """Run one simulation (default: the paper's base case) and print its summary."""
    cfg = _load(config, preset, assignments or [])
    _check_run_outputs(cfg, out_file, plot, force)
    from .simulate import simulate

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = _simulate_with_progress(simulate, cfg, quiet)
    for w in caught:
        err.print(f"warning: {w.message}", markup=False, highlight=False)
    _print_summary(result)
    result.dataset.attrs["config_source"] = _source(config, preset, assignments)
    saved, code = _save_run(result, cfg, out_file, plot, force)
    if not result.success:
        done = result.dataset.attrs["steps_done"]
        where = f"saved in {saved}" if saved is not None else "could not be saved"
        message = result.message
        if result.status == "interrupted" and _state["signal"] not in (None, signal.SIGINT):
            message = message.replace("interrupted", _signal_name(), 1)
        raise CliError(
            f"run {result.status}: {message}; the {done} steps computed are {where} "
            f"(attribute status = {result.status!r})",
            _signal_code() if result.status == "interrupted" else FAILED,
        )
    if _state["signal"] is not None:  # a signal arrived while the outputs were saved
        raise CliError(f"{_signal_name()} after the run; its results are saved",
                       _signal_code())  # fmt: skip
    if code:
        raise CliError("the run finished but an output could not be written where asked", code)


def _source(config: Path | None, preset: str | None, assignments: list[str] | None) -> str:
    """Where a command's configuration comes from: ``file x.toml`` or ``preset paper``,
    with the number of ``--set`` overrides."""
    source = f"file {config.name}" if config is not None else f"preset {preset or 'paper'}"
    n_set = len(assignments or [])
    return source + (f" + {n_set} --set" if n_set else "")


def _simulate_with_progress(simulate, cfg, quiet: bool):  # noqa: ANN001, ANN202
    if quiet or not err.is_terminal:
        return simulate(cfg)
    from rich.progress import BarColumn, Progress, TimeRemainingColumn

    with Progress(
        "[progress.description]{task.description}", BarColumn(), "{task.completed}/{task.total}",
        TimeRemainingColumn(), console=err, transient=True,
    ) as bar:  # fmt: skip
        tasks = []  # the bar is added at the first report, with its total

        def progress(done: int, total: int) -> None:
            if not tasks:
                tasks.append(bar.add_task("steps", total=total))
            bar.update(tasks[0], completed=done, total=total)

        return simulate(cfg, progress=progress)


def _print_summary(result) -> None:  # noqa: ANN001
    attrs = result.dataset.attrs
    table = Table(title="slabtrack summary (maxima over every time step)")
    for col in ("sensor x [m]", "rail defl. [mm]", "slab defl. [mm]", "rail M [kN m]",
                "slab M [kN m]"):  # fmt: skip
        table.add_column(escape(col), justify="right")
    for row in result.summary():
        table.add_row(
            f"{row['sensor_x']:g}",
            f"{row['max_rail_deflection'] * 1e3:.4f}",
            f"{row['max_slab_deflection'] * 1e3:.4f}",
            f"{row['max_rail_moment'] * 1e-3:.3f}",
            f"{row['max_slab_moment'] * 1e-3:.3f}",
        )
    out.print(table)
    m = result.metrics()
    if "max_contact_force" in m:
        out.print(
            f"contact force: min {m['min_contact_force'] * 1e-3:.3f} kN, "
            f"max {m['max_contact_force'] * 1e-3:.3f} kN"
        )
    out.print(f"max foundation force: {m['max_foundation_force'] * 1e-3:.3f} kN")
    out.print(
        f"{attrs['steps_done']} of {attrs['n_steps']} steps of {attrs['time_step']:g} s, "
        f"{attrs['track_dofs']} track DOFs + {attrs['vehicle_dofs']} vehicle DOFs; "
        f"solver {attrs['solver_time']:.3f} s, wall {attrs['wall_time']:.3f} s; "
        f"status {attrs['status']}"
    )


@app.command("sweep", cls=_Command)
def sweep_command(
    study_file: Annotated[
        Path | None, typer.Argument(help="Study TOML; default: the paper's Table 3 grid.")
    ] = None,
    workers: Annotated[int, typer.Option("--workers", "-w", help="LocalCluster workers.")] = 2,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Address of a running Dask scheduler.")
    ] = None,
    out_dir: Annotated[Path, typer.Option("--out", "-o", help="Output folder.")] = Path("sweep"),
    retry_failed: Annotated[
        bool, typer.Option("--retry-failed", help="Run recorded failures again.")
    ] = False,
    quiet: QuietOption = False,
    force: Annotated[
        bool, typer.Option("--force", help="Run into a folder that holds another study.")
    ] = False,
    connect_timeout: Annotated[
        float, typer.Option("--connect-timeout", help="Seconds to reach --scheduler.")
    ] = 5.0,
    worker_timeout: Annotated[
        float,
        typer.Option("--worker-timeout", help="Seconds to wait for a --scheduler's workers."),
    ] = 30.0,
) -> None:
    """Run a parameter study on Dask; re-running finishes what is missing."""
    from .cluster import SchedulerError, scheduler_address
    from .studies import load_study, run_study, write_outputs

    if workers < 1:
        raise CliError(f"--workers = {workers}: must be at least 1")
    for flag, seconds in (("--connect-timeout", connect_timeout),
                          ("--worker-timeout", worker_timeout)):  # fmt: skip
        if not seconds > 0:
            raise CliError(f"{flag} = {seconds}: must be > 0 seconds")
    if scheduler is not None:
        try:
            scheduler_address(scheduler)
        except ValueError as exc:
            raise CliError(str(exc)) from None
    if out_dir.exists() and not out_dir.is_dir():
        raise CliError(f"--out {out_dir}: is a file, not a folder")
    study = load_study(study_file)
    started = time.perf_counter()
    options = {"force": force, "connect_timeout": connect_timeout,
               "worker_timeout": worker_timeout,
               "log": lambda line: err.print(line, markup=False, highlight=False)}  # fmt: skip
    try:
        summary = _run_study_with_progress(run_study, study, out_dir, workers, scheduler,
                                           retry_failed, quiet, options)  # fmt: skip
    except KeyboardInterrupt:
        with _Deferred():
            write_outputs(study, out_dir)
        raise CliError(
            f"{_signal_name()}; finished cases are kept in {out_dir}/cases: run the same "
            "command again to compute the rest",
            _signal_code(),
        ) from None
    except SchedulerError as exc:
        raise CliError(str(exc), FAILED) from None
    for line in _warning_lines(summary["warnings"], summary["computed"], out_dir):
        err.print(line, markup=False, highlight=False)
    with _Deferred():
        paths = write_outputs(study, out_dir)
    if not summary["computed"]:
        included = "nothing to compute, so no cluster was started"
    elif scheduler is None:
        included = "cluster start included"
    else:
        included = "connection to the scheduler included"
    out.print(
        f"{len(study.cases)} cases: {summary['computed']} computed, {summary['skipped']} "
        f"already done, {summary['failed']} failed; {time.perf_counter() - started:.1f} s "
        f"wall ({included})"
    )
    out.print("wrote " + ", ".join(str(p) for p in paths.values()), markup=False)
    if summary["failed"]:
        raise CliError(f"{summary['failed']} case(s) failed: see {out_dir}/report.md", FAILED)
    if _state["signal"] is not None:  # arrived while the outputs were written
        raise CliError(f"{_signal_name()} after the study; its results are saved",
                       _signal_code())  # fmt: skip


def _warning_lines(said: dict[str, int], computed: int, out_dir: Path) -> list[str]:
    """One line per kind of warning of a study's cases: messages that differ only in
    their numbers (a case's own frequencies, say) are one kind, counted together."""
    import re

    kinds: dict[str, list[tuple[str, int]]] = {}
    for message, count in said.items():
        kinds.setdefault(re.sub(r"\d+(\.\d+)?(e[-+]?\d+)?", "#", message), []).append(
            (message, count))  # fmt: skip
    lines = []
    for variants in kinds.values():
        first, count = variants[0][0], sum(n for _, n in variants)
        more = (f" [{len(variants)} variants with each case's own numbers: see the records "
                f"in {out_dir}/cases]" if len(variants) > 1 else "")  # fmt: skip
        lines.append(f"warning ({count} of {computed} cases): {first}{more}")
    return lines


def _run_study_with_progress(run_study, study, out_dir, workers, scheduler, retry, quiet, options):  # noqa: ANN001, ANN202, E501
    kwargs = {"workers": workers, "scheduler": scheduler, "retry_failed": retry, **options}
    if quiet or not err.is_terminal:
        return run_study(study, out_dir, **kwargs)
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    with Progress("cases", BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                  console=err, transient=True) as bar:  # fmt: skip
        task = bar.add_task("cases", total=len(study.cases))
        return run_study(study, out_dir, progress=lambda d, t: bar.update(task, completed=d),
                         **kwargs)  # fmt: skip


@app.command("validate", cls=_Command)
def validate_command(
    out_dir: Annotated[
        Path, typer.Option("--out", "-o", help="Folder for validation.csv and the figure.")
    ] = Path("validation"),
    speeds: Annotated[
        list[float] | None,
        typer.Option("--speeds", help="Speeds \\[m/s] (repeatable); default: Table 1's."),
    ] = None,
    element_length: Annotated[
        float, typer.Option("--element-length", help="FE element length \\[m].")
    ] = 0.25,
    workers: Annotated[int, typer.Option("--workers", "-w", help="Parallel processes.")] = 2,
    force: ForceOption = False,
    quiet: QuietOption = False,
) -> None:
    """Reproduce the paper's Table 1 / Figure 4 and check the coupled model."""
    from .validation import compute_validation, validation_lines, write_validation

    if element_length <= 0:
        raise CliError(f"--element-length = {element_length}: must be > 0")
    if workers < 1:
        raise CliError(f"--workers = {workers}: must be at least 1")
    for v in speeds or []:
        if not 0 <= v < 1000:
            raise CliError(f"--speeds {v}: must lie in 0 .. 1000 m/s")
    if out_dir.exists() and not out_dir.is_dir():
        raise CliError(f"--out {out_dir}: is a file, not a folder")
    if out_dir.is_dir():  # created by the run otherwise
        _check_output(out_dir / "validation.csv", force)
    validation = _validate_with_progress(compute_validation, speeds, element_length, workers,
                                         quiet)  # fmt: skip
    paths = write_validation(validation, out_dir)
    for line in validation_lines(validation):
        out.print(line, markup=False, highlight=False)
    out.print("wrote " + ", ".join(str(p) for p in paths.values()), markup=False)
    if not validation.ok:
        raise CliError("validation failed: an FE error is above its bar", FAILED)


def _validate_with_progress(compute, speeds, element_length, workers, quiet):  # noqa: ANN001, ANN202
    """``compute(speeds, element_length, workers)`` with a progress bar on a terminal."""
    if quiet or not err.is_terminal:
        return compute(speeds, element_length, workers)
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    with Progress("speeds, then 3 checks", BarColumn(), MofNCompleteColumn(),
                  TimeRemainingColumn(), console=err, transient=True) as bar:  # fmt: skip
        tasks = []

        def progress(done: int, total: int) -> None:
            if not tasks:
                tasks.append(bar.add_task("validation", total=total))
            bar.update(tasks[0], completed=done, total=total)

        return compute(speeds, element_length, workers, progress=progress)


@app.command("isolation", cls=_Command)
def isolation_command(
    config: ConfigArgument = None,
    reference: Annotated[
        str | None,
        typer.Option("--reference", "-r", help="direct_fixation (default) or a TOML file "
                     "whose track sections are the reference track."),
    ] = None,
    passby: Annotated[
        bool | None,
        typer.Option("--passby/--no-passby", help="Also run the time-domain pass-by on both "
                     "tracks (default: isolation.passby)."),
    ] = None,
    out_dir: Annotated[
        Path, typer.Option("--out", "-o", help="Output folder.")
    ] = Path("isolation"),
    preset: PresetOption = None,
    assignments: SetOption = None,
    force: ForceOption = False,
    quiet: QuietOption = False,
) -> None:
    """Insertion loss of the floating slab against a reference track, in 1/3-octave bands."""
    from .isolation import isolation

    cfg = _load(config, preset, assignments or [])
    if reference is not None and reference != "direct_fixation" and not Path(reference).is_file():
        raise CliError(f"--reference {reference}: not direct_fixation and no such file")
    if out_dir.exists() and not out_dir.is_dir():
        raise CliError(f"--out {out_dir}: is a file, not a folder")
    if out_dir.is_dir():
        for name in ("isolation.nc", "bands.csv", "report.md"):
            _check_output(out_dir / name, force)
    else:  # created when the results are written
        from .outputs import check_folder

        check_folder(out_dir.parent, flag="--out", output=out_dir)
    started = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = _isolation_with_progress(isolation, cfg, reference, passby, quiet,
                                          _source(config, preset, assignments))  # fmt: skip
    for w in caught:
        err.print(f"warning: {w.message}", markup=False, highlight=False)
    paths = result.write(out_dir, force=force)
    _print_isolation(result)
    out.print(f"{time.perf_counter() - started:.1f} s wall", markup=False)
    out.print("wrote " + ", ".join(str(p) for p in paths.values()), markup=False)


def _isolation_with_progress(isolation, cfg, reference, passby, quiet: bool, source=None):  # noqa: ANN001, ANN202
    if quiet or not err.is_terminal:
        return isolation(cfg, reference, passby=passby, source=source)
    from rich.progress import BarColumn, Progress, TimeRemainingColumn

    with Progress("[progress.description]{task.description}", BarColumn(),
                  TimeRemainingColumn(), console=err, transient=True) as bar:  # fmt: skip
        tasks: dict[str, object] = {}

        def progress(stage: str, done: int, total: int) -> None:
            if stage not in tasks:
                tasks[stage] = bar.add_task(f"pass-by, {stage} track", total=total)
            bar.update(tasks[stage], completed=done, total=total)

        return isolation(cfg, reference, passby=passby, progress=progress, source=source)


def _print_isolation(result) -> None:  # noqa: ANN001
    ds = result.dataset
    table = Table(title="insertion loss of the floating slab (invert force, dB re 1 N)")
    cols = ["band [Hz]", "L slab [dB]", "L ref [dB]", "IL [dB]"]
    if "insertion_loss_passby" in ds:
        cols += ["IL pass-by [dB]"]
    for col in cols:
        table.add_column(escape(col), justify="right")
    unresolved = False
    for row in result.band_table().itertuples(index=False):
        numbers = list(row[1:4]) + ([row[-1]] if "insertion_loss_passby" in ds else [])
        unresolved |= not all(map(math.isfinite, numbers))
        table.add_row(f"{row[0]:g}", *(f"{v:.1f}" if math.isfinite(v) else "–" for v in numbers))
    for line in ds.attrs.get("case", "").splitlines():
        out.print(line, markup=False, highlight=False)
    out.print(table)
    if unresolved:
        out.print("–: no value (a band the pass-by's window does not resolve, or one the "
                  "roughness spectrum does not reach; see report.md)", markup=False)  # fmt: skip
    for note in result.notes:
        out.print(f"- {note}", markup=False, highlight=False)


@config_app.command("show", cls=_Command)
def config_show(
    preset: Annotated[str | None, typer.Option("--preset", "-p", help="Preset name.")] = None,
    config: Annotated[Path | None, typer.Argument(help="TOML file to complete.")] = None,
) -> None:
    """Print a complete, commented TOML configuration to save and edit."""
    cfg = _load(config, preset, [])
    sys.stdout.write(cfg.to_toml())


def main() -> None:
    """Console entry point: map expected errors to one message and an exit status."""
    _state.update(signal=None, defer=False, debug="--debug" in sys.argv[1:2])
    handled = [signal.SIGINT, signal.SIGTERM] + ([signal.SIGHUP] if hasattr(signal, "SIGHUP")
                                                  else [])  # fmt: skip
    previous = {}
    try:
        for signum in handled:
            if signal.getsignal(signum) is not signal.SIG_IGN:  # nohup, background jobs
                previous[signum] = signal.signal(signum, _on_signal)
    except ValueError:  # not the main thread: keep the handlers as they are
        pass
    try:
        _main_body()
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def _main_body() -> None:
    try:
        code = app(standalone_mode=False)
        if isinstance(code, int) and code:  # typer turns KeyboardInterrupt into Exit(130)
            _fail(_signal_name() if code == 130 else f"exit status {code}",
                  _signal_code() if code == 130 else code)  # fmt: skip
    except CliError as exc:
        _fail(str(exc), exc.code)
    except KeyboardInterrupt:
        _fail(_signal_name(), _signal_code())
    except Exception as exc:  # noqa: BLE001 - last resort: no traceback without --debug
        if _is_input_error(exc):
            _fail(str(exc), BAD_INPUT)
        import click

        if isinstance(exc, click.exceptions.ClickException):
            if _state["debug"]:
                _print_traceback()
            exc.show()
            sys.exit(BAD_INPUT)
        if isinstance(exc, click.exceptions.Exit):
            sys.exit(exc.exit_code)
        if isinstance(exc, click.exceptions.Abort):
            _fail(_signal_name(), _signal_code())
        _fail(f"error: {type(exc).__name__}: {exc}", FAILED)
    sys.exit(0)


def _is_input_error(exc: Exception) -> bool:
    """True for an error in the input: configuration, outputs, an existing file.

    Imported here, on the error path, so that ``slabtrack --help`` loads no pydantic.
    """
    from .config import ConfigError
    from .outputs import OutputError

    return isinstance(exc, (ConfigError, OutputError, FileExistsError))


def _print_traceback() -> None:
    import traceback

    if sys.exc_info()[0] is not None:
        traceback.print_exc()


def _fail(message: str, code: int) -> None:
    """Print ``message`` (after the traceback with ``--debug``) and exit with ``code``."""
    if _state["debug"]:
        _print_traceback()
    err.print(message, markup=False, highlight=False)
    sys.exit(code)


if __name__ == "__main__":
    main()
