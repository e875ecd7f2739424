"""Command line: ``esmc run`` (one mixture) and ``esmc sweep`` (many points, local cores or Dask).

Examples
--------
``esmc run``
    The default run (esmc.defaults: Fig. 5's point m1/m2 = 4, x1 = 1/2, phi = 0.2, alpha = 0.9;
    replicas at a*(0) = 0.1 and 0.2, eta* extrapolated to a* -> 0; about 8 s of simulation, +-1 % at 95 %).
``esmc run --mass-ratio 4 --size-ratio 1 --x1 0.5 --phi 0.2 --alpha 0.9 --particles 100000 --replicas 10 --seed 1 --json --out run.npz``
    The paper's run size; JSON summary on stdout, results and time series in ``run.npz``.
``esmc run ... --resume``
    Continue a run that was interrupted (Ctrl-C, SIGTERM, kill -9) from its checkpoint.

``esmc sweep --param phi=0.1,0.2,0.3 --param alpha=0.9,0.7 --particles 20000 --replicas 8 --out sweep.csv``
    Every combination, on all local cores; ``--dask-local N`` or ``--scheduler tcp://HOST:PORT``
    for Dask.  Finished replica blocks are kept in ``OUT.parts/``: rerun the same command
    after an interruption and only the missing ones are computed.
``esmc sweep spec.toml``
    The same from a TOML specification (see ``esmc.sweep``).

Outputs.  Every output (``--out``, the checkpoint, a sweep's table and results folder) is
checked for writability before anything is simulated.  An existing ``--out`` file is replaced
only by a rerun of the same run (its own output: the same run record) or with ``--overwrite``; an
existing checkpoint only with ``--resume`` (continue it) or ``--overwrite`` (start afresh).  A second ``esmc`` writing the same output is
refused (``OUT.lock``, released when its holder dies, even by ``kill -9``).
Limits: a run may plan at most 1e7 steps (``--max-steps``); ``--threads`` from 1 to the cores.

Exit status: 0 done; 1 non-finite results (never returned); 2 bad input, a bad checkpoint,
an unwritable or busy output; 130 interrupted by SIGINT, 143 by SIGTERM (state
checkpointed; rerun the same command with ``--resume``; a sweep: rerun the same command).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import signal
import sys
import warnings

def _g(v):
    """A default as the help texts print it (numbers %g, sequences comma-separated)."""
    if isinstance(v, (list, tuple)):
        return ",".join(_g(x) for x in v)
    return f"{v:g}" if isinstance(v, float) else str(v)


def _floats(text):
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers; got {text!r}") from None


def _auto_or_float(name):
    def parse(text):
        if text == "auto":
            return "auto"
        try:
            return float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number or 'auto'; got {text!r}") from None
    return parse


def _names(text):
    return [v.strip() for v in text.split(",") if v.strip()]


def _sci(x) -> str:
    """``1e7`` for 10_000_000 (how the help texts print a limit)."""
    return f"{x:.0e}".replace("e+0", "e").replace("e+", "e")


def build_parser() -> argparse.ArgumentParser:
    # imported here, not at the top: esmc.defaults imports granvisc (numpy), which must load after
    # main() has installed its Ctrl-C/SIGTERM handling (an early interrupt is then one line)
    from granvisc.cli_args import add_mixture_args

    from .defaults import CHECKPOINT_DIR, CHECKPOINT_EVERY, CHECKPOINT_SUFFIX, MAX_STEPS, MIXTURE, MIXTURE_LABEL, RUN
    from .estimate import ESTIMATORS

    p = argparse.ArgumentParser(prog="esmc", description="Enskog simulation Monte Carlo of uniform shear flow (granular mixtures)")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="simulate one mixture and estimate eta*", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    add_mixture_args(r, MIXTURE, title=f"mixture (binary shorthand, or --masses/--diameters/--fractions for any s; "
                     f"the defaults are {MIXTURE_LABEL}: " + ", ".join(f"{k} = {_g(v)}" for k, v in MIXTURE.items())
                     + ")")
    s = r.add_argument_group("simulation (defaults: esmc.defaults.RUN, also those of esmc.simulate)")
    s.add_argument("--particles", type=int, default=RUN["particles"], help="particles per replica (default %(default)s)")
    s.add_argument("--replicas", type=int, default=RUN["replicas"], help="independent replicas (default %(default)s)")
    s.add_argument("--seed", type=int, default=RUN["seed"], help="random seed (default %(default)s)")
    s.add_argument("--shear", type=_floats, default=list(RUN["shear"]),
                   help="initial reduced shear rate a*(0); comma-separated for several: replica r runs at the "
                        f"(r mod n)-th (default {_g(RUN['shear'])})")
    s.add_argument("--duration", type=float, default=RUN["duration"],
                   help="run length in collision times nu*t (default %(default)g)")
    s.add_argument("--burn-in", type=_auto_or_float("--burn-in"), default=RUN["burn_in"],
                   help="initial part left out of the averages, nu*t, or 'auto' (5 relaxation times of the slowest "
                        "species, at least 5) (default %(default)s)")
    s.add_argument("--time-step", dest="h", type=_auto_or_float("--time-step"), default=RUN["h"],
                   help="nu*dt, or 'auto' (at most 1 %% of a species colliding per step) (default %(default)g)")
    s.add_argument("--estimator", choices=ESTIMATORS, default=RUN["estimator"],
                   help="eta* estimator: 'extrapolate' fits eta0 + k a*^2 over the shear rates, 'plateau' averages "
                        "one rate (biased by k a*^2), 'auto' is 'extrapolate' for two or more rates (default "
                        "%(default)s)")
    s.add_argument("--measure", type=_names, default=None, metavar="NAMES",
                   help="diagnostics to measure, comma-separated among eta, pressure, zeta, gamma, c, literal "
                        "(default: all); the others are not computed")
    s.add_argument("--threads", type=int, default=None,
                   help="threads, from 1 to the number of cores numba may use (default: all of them)")
    s.add_argument("--max-steps", type=int, default=None,
                   help=f"most steps (duration / time step) a run may plan (default {_sci(MAX_STEPS)}; a "
                        "larger plan is refused with the valid range of --time-step)")
    o = r.add_argument_group("output and checkpoints")
    o.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    o.add_argument("--out", default=None, help="write results and time series to this .npz")
    o.add_argument("--checkpoint", default=None,
                   help=f"checkpoint file (default: next to --out, OUT without .npz and with {CHECKPOINT_SUFFIX}; "
                        f"without --out, {CHECKPOINT_DIR}/run-<hash of the parameters>{CHECKPOINT_SUFFIX} in the "
                        "working directory)")
    o.add_argument("--checkpoint-every", type=float, default=CHECKPOINT_EVERY,
                   help="seconds between checkpoints (default %(default)g)")
    o.add_argument("--resume", action="store_true", help="continue from the checkpoint if there is one")
    o.add_argument("--overwrite", action="store_true",
                   help="replace an existing --out file that is not this run's own output, and start afresh over an "
                        "existing checkpoint (without it and without --resume, such files are refused, never "
                        "overwritten)")
    o.add_argument("--keep-checkpoint", action="store_true", help="keep the checkpoint after the run")
    o.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="progress bar on stderr (default: only when stderr is a terminal)")
    o.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")
    o.add_argument("--no-theory", action="store_true", help="do not compute the theory's values")
    _sweep_parser(sub)
    return p


def _sweep_parser(sub):
    from granvisc.cli_args import add_mixture_args
    from granvisc.defaults import SHORTHAND as SHORTHAND_DEFAULTS

    from .defaults import MAX_STEPS, RESULTS_SUFFIX, RUN, SWEEP_OUT, SWEEP_SEED
    from .sweep import SWEEPABLE

    w = sub.add_parser(
        "sweep", help="simulate many parameter points (replica blocks on all local cores, or a Dask cluster)",
        description="Simulate every point of a grid (and/or a list of points) and write one tidy table (CSV, or "
        "Parquet for a .parquet --out) with the parameters, the estimates and their standard errors, the "
        "theory, and provenance. Replica blocks run on all local cores (or on Dask); finished blocks are kept in "
        "the results folder, so rerunning the same command after an interruption computes only what is missing.",
    )
    w.add_argument("spec", nargs="?", default=None, help="TOML sweep specification (optional; flags override it)")
    required = "required, unless the spec's [mixture] gives it or it is swept"
    add_mixture_args(w, SHORTHAND_DEFAULTS, title="fixed mixture parameters (over the spec's [mixture])",
                     notes={"phi": required, "alpha": required})
    w.add_argument("--param", action="append", default=None, metavar="NAME=START:STOP:NUM",
                   help=f"swept parameter ({', '.join(SWEEPABLE)}) or NAME=v1,v2,...; repeat for a grid")
    s = w.add_argument_group("simulation (per point)")
    # default None: a spec's [esmc] table may set them; unset, esmc.defaults.RUN applies (named in the help)
    s.add_argument("--particles", type=int, default=None, help=f"particles per replica (default {_g(RUN['particles'])})")
    s.add_argument("--replicas", type=int, default=None, help=f"replicas per point (default {_g(RUN['replicas'])})")
    s.add_argument("--duration", type=float, default=None, help=f"run length, nu*t (default {_g(RUN['duration'])})")
    s.add_argument("--burn-in", type=_auto_or_float("--burn-in"), default=None,
                   help=f"nu*t or 'auto' (default {_g(RUN['burn_in'])})")
    s.add_argument("--time-step", dest="h", type=_auto_or_float("--time-step"), default=None,
                   help=f"nu*dt or 'auto' (default {_g(RUN['h'])})")
    s.add_argument("--shear", type=_floats, default=None,
                   help=f"initial a*(0), comma-separated for several (default {_g(RUN['shear'])})")
    s.add_argument("--measure", type=_names, default=None, metavar="NAMES", help="diagnostics (default all)")
    s.add_argument("--seed", type=int, default=None,
                   help=f"sweep seed (default {SWEEP_SEED}); point seeds derive from it")
    s.add_argument("--replicas-per-task", type=int, default=None,
                   help="replicas per task (default: all replicas of a point in one task)")
    s.add_argument("--max-steps", type=int, default=None,
                   help=f"most steps (duration / time step) a point may plan (default {_sci(MAX_STEPS)})")
    s.add_argument("--no-theory", action="store_true", help="no theory columns")
    r = w.add_argument_group("output and where it runs")
    r.add_argument("--out", default=None, help=f"output table: a .parquet name writes Parquet, any other CSV "
                   f"(default {SWEEP_OUT})")
    r.add_argument("--overwrite", action="store_true",
                   help="replace an existing --out that is not this same sweep's table (without it, such a file is "
                   "refused before anything runs; a rerun of the same sweep replaces its own table)")
    r.add_argument("--results", default=None, help=f"folder of per-block results (default: OUT{RESULTS_SUFFIX}; kept)")
    r.add_argument("--workers", type=int, default=None, help="local worker processes (default: all cores)")
    r.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT", help="run on this Dask scheduler")
    r.add_argument("--dask-local", type=int, default=None, metavar="N", help="start a Dask LocalCluster of N workers")
    r.add_argument("--progress", dest="progress", action="store_true", default=None,
                   help="progress bar (default: when stderr is a terminal)")
    r.add_argument("--no-progress", dest="progress", action="store_false")


def _positive_or_none(value, flag):
    if value is not None and (isinstance(value, bool) or not isinstance(value, int) or value < 1):
        raise ValueError(f"{flag} must be an integer >= 1; got {value!r}")
    return value


def sweep(args) -> int:
    from pathlib import Path

    from runkit import outputs as _outputs

    from ._io import OutputLock, check_writable
    from .defaults import RESULTS_SUFFIX, SWEEP_OUT, SWEEP_SEED
    from .sweep import (DEFAULT_SETTINGS, ResultStore, SpecError, assemble, load_spec, plan_sweep, run_plan,
                        settings_from_spec, spec_points, write_table)

    spec = load_spec(args.spec) if args.spec else {}
    if "theory" in spec:
        raise SpecError("this spec has a [theory] table: run it with  granvisc sweep")
    points = spec_points(spec, args, args.param)
    sim, opts = settings_from_spec(spec.get("esmc", {}))
    for k in ("particles", "replicas", "duration", "burn_in", "h", "shear", "measure"):
        if getattr(args, k) is not None:
            sim[k] = getattr(args, k)
    settings = {**DEFAULT_SETTINGS, **sim}
    seed = args.seed if args.seed is not None else spec.get("seed", SWEEP_SEED)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63:
        raise ValueError(f"seed must be an integer in [0, 2**63); got {seed!r}")
    per_task = args.replicas_per_task if args.replicas_per_task is not None else opts.get("replicas_per_task")
    theory = not args.no_theory and opts.get("theory", True)
    run_opts = spec.get("run", {})
    workers = _positive_or_none(args.workers if args.workers is not None else run_opts.get("workers"), "--workers")
    dask_local = _positive_or_none(args.dask_local if args.dask_local is not None else run_opts.get("dask_local"),
                                   "--dask-local")
    _positive_or_none(args.max_steps, "--max-steps")
    out = Path(args.out or spec.get("out", SWEEP_OUT))
    results = Path(args.results or run_opts.get("results", str(out) + RESULTS_SUFFIX))

    plan = plan_sweep(points, settings, seed=seed, replicas_per_task=per_task, max_steps=args.max_steps)
    # every output is checked before anything runs (runkit.outputs): an existing file that is not this same
    # sweep's table is refused without --overwrite; a bad path is one line
    key = _outputs.request_key({"command": "esmc sweep", "points": [p[0] for p in plan.points], "seed": seed,
                                "theory": bool(theory)})
    _outputs.plan([_outputs.Output(out, "--out", table=True), _outputs.Output(results, "--results", "folder")],
                  key=key, overwrite=args.overwrite)
    check_writable(out, "--out")
    check_writable(results / "probe", "--results", create_dirs=True)
    from . import cost as _ecost  # memory (refused beyond what is available) and time, before anything runs

    todo = [t for t in plan.tasks if not ResultStore(results).has(t.key)]
    told = _ecost.check_sweep(todo, 1 if (workers is None and len(todo) <= 1) else workers)
    if args.progress or (args.progress is None and sys.stderr.isatty()):
        print(f"esmc sweep: {len(todo)} of {len(plan.tasks)} replica blocks to run, {told.text()}", file=sys.stderr)
    command = _outputs.command_line("esmc", sys.argv[1:] if _STATE.get("argv") is None else _STATE["argv"])
    on_disk = _outputs.OnDisk(command, results=results, blocks=lambda: plan.blocks_done(ResultStore(results)),
                              total=len(plan.tasks), unit="replica blocks")
    with OutputLock(out, "--out"):
        store = ResultStore(results)
        try:
            stats = run_plan(plan, store, workers=workers, scheduler=args.scheduler or run_opts.get("scheduler"),
                             dask_local=dask_local, progress=args.progress)
            table, _ = assemble(plan.points, store, sweep_seed=seed, theory=theory)
            from runkit.signals import deferred_signals

            with deferred_signals():  # a signal while the table is written acts after it is recorded as written
                files = write_table(table, out, key=key)
                on_disk.tables = list(files)
        except KeyboardInterrupt as exc:
            print(f"esmc: {on_disk.message(_kind(exc))}", file=sys.stderr)
            return _exit_code(exc)
    print(f"wrote {len(plan.points)} points to " + " and ".join(str(f) for f in files)
          + f"; {stats.computed} replica blocks computed, {stats.reused} reused (results in {results}), "
            f"{stats.backend}, {stats.wall_seconds:.1f} s")
    return 0


def _mixture(args):
    import granvisc
    from granvisc.cli_args import mixture_kwargs

    from .defaults import MIXTURE

    return granvisc.Mixture(**mixture_kwargs(args, MIXTURE))


def _fmt(v, se=None):
    import numpy as np

    if v is None:
        return "-"
    if se is None or not np.isfinite(se):
        return f"{v:.5g}"
    return f"{v:.5g} +- {se:.2g}"


def _report(res) -> str:
    import numpy as np

    th = res.theory or {}
    lines = []
    p = res.params

    def row(name, v, se=None, tv=None):
        lines.append(f"  {name:<18} {_fmt(v, se):<26} {'' if tv is None else _fmt(tv)}")

    lines.append(f"esmc: {p['replicas']} replicas x {p['particles']} particles, {p['duration']:g} collision times, "
                 f"a*(0) = {', '.join(f'{a:g}' for a in p['shear'])}, seed {p['seed']}"
                 + (", hard disks (d = 2)" if p["mixture"].get("dimension") == 2 else ""))
    lines.append(f"  {'':<18} {'simulation':<26} theory")
    row("eta*", res.eta, res.eta_stderr, th.get("eta"))
    row("eta*_kinetic", res.eta_kinetic, res.eta_kinetic_stderr, th.get("eta_kinetic"))
    row("eta*_collisional", res.eta_collisional, res.eta_collisional_stderr, th.get("eta_collisional"))
    for i in range(len(res.gamma)):
        row(f"gamma_{i + 1}", float(res.gamma[i]), float(res.gamma_stderr[i]),
            th["gamma"][i] if "gamma" in th else None)
    for i in range(0 if res.c is None else len(res.c)):
        row(f"c_{i + 1}", float(res.c[i]), float(res.c_stderr[i]), th["c"][i] if "c" in th else None)
    row("zeta*", res.zeta, res.zeta_stderr, th.get("zeta"))
    row("p*", res.pressure, res.pressure_stderr, th.get("pressure"))
    if res.eta is not None and res.eta_ci95 is not None and all(np.isfinite(res.eta_ci95)):
        lines.append(f"  eta* 95 % interval [{res.eta_ci95[0]:.5g}, {res.eta_ci95[1]:.5g}] (Student t, "
                     f"{res.eta_dof:.3g} dof; +- is one standard error); estimator {res.estimator}"
                     + (f", which removed the plateau's non-Newtonian bias {res.eta_bias:+.3g} (k = {res.eta_slope:.3g} +- "
                        f"{res.eta_slope_stderr:.2g})" if res.estimator == "extrapolate" else
                        " (not bias-corrected: k a*^2 remains)"))
    lines.append(f"  mean a* in the window {res.a_star:.4g}; {res.collisions_per_particle:.4g} collisions per particle; "
                 f"{res.candidates:.4g} candidates, {res.collisions:.4g} collisions; {res.wall_seconds:.3g} s")
    if res.theory is None:
        lines.append("  (no theory values: this granvisc has no shear_viscosity"
                     + (f" for dimension {p['mixture']['dimension']})" if "dimension" in p["mixture"] else ")"))
    return "\n".join(lines)


def save_npz(path, res) -> None:
    """Results (JSON summary) and time series in one ``.npz``, written atomically (:func:`runkit.files.atomic_open`:
    temp file, fsync, rename, the directory fsynced)."""
    import numpy as np

    from runkit.files import atomic_open

    arrays = {f"series_{k}": np.asarray(v) for k, v in res.series.items()}
    arrays.update({f"replica_{k}": np.asarray(v) for k, v in res.replica_values.items()})
    with atomic_open(os.fspath(path), fsync_dir=True) as fh:
        np.savez(fh, summary=np.array(json.dumps(res.to_dict(), sort_keys=True)), **arrays)


@contextlib.contextmanager
def _sigterm_as_keyboard_interrupt():
    """SIGTERM raises :class:`runkit.signals.Interrupted` (a KeyboardInterrupt) in the main thread while the block runs.

    SIGINT raises KeyboardInterrupt; outside the main thread (an embedding program) signals are left alone.
    """
    from runkit.signals import install_sigterm, restore_sigterm

    previous = install_sigterm()
    try:
        yield
    finally:
        restore_sigterm(previous)


def _is_sigterm(exc) -> bool:
    return getattr(exc, "signum", None) == signal.SIGTERM or str(exc).startswith("SIGTERM")


def _exit_code(exc) -> int:
    return 143 if _is_sigterm(exc) else 130


def _kind(exc) -> str:
    return "SIGTERM" if _is_sigterm(exc) else "interrupted"


def _checkpoint_path(args, kwargs, mix):
    """The checkpoint file this run will use (the default one depends on the run's parameters)."""
    from . import api as _sim

    if args.checkpoint is not None:
        return args.checkpoint
    if args.out is not None:
        return _sim.default_checkpoint_path(out=args.out)
    return _sim.default_checkpoint_path(_run_params(mix, kwargs))


def _run_params(mix, kwargs) -> dict:
    """The run record (``params``) that :func:`esmc.simulate` will write for these ``esmc run`` arguments."""
    from . import api as _sim

    plan_kw = {k: kwargs[k] for k in ("particles", "replicas", "seed", "shear", "duration", "burn_in", "h",
                                      "estimator", "measure", "max_steps")}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # simulate issues them, once
        _, params, _, _ = _sim.plan(mix, thermostat=True, **plan_kw)
    return params


def _same_run(path, mix, kwargs, theory: bool) -> bool:
    """True if ``path`` is the output of this same run (the one rule of runkit.outputs: a rerun may replace its
    own output): an ``esmc run`` .npz whose run record (``params``: mixture, seed, sizes, ...) and theory column
    are those this run will write.  Anything else, or a file that cannot be read as one, is not."""
    import numpy as np

    from .result import jsonable

    try:
        with np.load(path, allow_pickle=False) as z:
            stored = json.loads(str(z["summary"]))
    except Exception:  # noqa: BLE001 - not an esmc run's output (or unreadable): not this run's
        return False
    return stored.get("params") == jsonable(_run_params(mix, kwargs)) and (stored.get("theory") is not None) == theory


def run(args) -> int:
    from . import api as _sim
    from . import checkpoint as _ckpt
    from ._io import OutputError, OutputLock, check_writable

    threads = _sim.threads_arg(args.threads)
    mix = _mixture(args)
    progress = sys.stderr.isatty() if args.progress is None else bool(args.progress)
    kwargs = dict(
        particles=args.particles,
        replicas=args.replicas,
        seed=args.seed,
        shear=args.shear[0] if len(args.shear) == 1 else args.shear,
        duration=args.duration,
        burn_in=args.burn_in,
        h=args.h,
        estimator=args.estimator,
        measure=args.measure,
        max_steps=args.max_steps,
    )
    ckpt = _checkpoint_path(args, kwargs, mix)  # also validates every run parameter, before anything is written
    _STATE["checkpoint"] = ckpt
    # every output is checked before the simulation: an unwritable one is an error now, not after the run
    from runkit.outputs import check_path  # symlink loops, dangling links, folders for files: one line each

    for path, flag in ((args.out, "--out"), (ckpt, "--checkpoint")):
        if path is not None:
            check_path(path, flag)
    if args.out is not None:
        check_writable(args.out, "--out")
        if os.path.abspath(args.out) == os.path.abspath(ckpt):
            raise OutputError(f"--out and --checkpoint are the same file ({args.out})")
    ckpt_dir = os.path.dirname(os.path.abspath(ckpt))
    check_writable(ckpt, "--checkpoint", create_dirs=True)
    locks = []
    try:
        _ckpt.make_dir(ckpt_dir)  # for the lock file (marked as esmc's: removed again below when empty)
        for path, what in ((args.out, "--out"), (ckpt, "checkpoint")):
            if path is not None:
                locks.append(OutputLock(path, what).acquire())
        # under the locks: nothing that exists is replaced without --resume or --overwrite
        have_ckpt = os.path.exists(ckpt)
        if have_ckpt and not args.resume and not args.overwrite:
            raise OutputError(
                f"checkpoint {ckpt} exists (an earlier run of these parameters was interrupted): pass --resume to "
                "continue it, or --overwrite to start afresh and replace it"
            )
        if (args.out is not None and os.path.exists(args.out) and not args.overwrite and not (args.resume and have_ckpt)
                and not _same_run(args.out, mix, kwargs, not args.no_theory)):
            raise OutputError(f"--out {args.out} exists and is not this run's output: pass --overwrite to replace it "
                              "(or choose another file)")
        return _run_locked(args, mix, kwargs, ckpt, threads, progress)
    finally:
        for lock in reversed(locks):
            lock.release()
        _ckpt.tidy_dir(ckpt_dir)  # only esmc's own folder, only if empty: a kept checkpoint keeps it


def _run_locked(args, mix, kwargs, ckpt, threads, progress) -> int:
    from . import api as _sim
    from . import checkpoint as _ckpt
    from .api import SimulationInterrupted

    started = False
    try:
        started = True
        res = _sim.simulate(
            mix, checkpoint=ckpt, threads=threads, progress=progress, checkpoint_every=args.checkpoint_every,
            resume=args.resume, keep_checkpoint=True,  # removed below, once the outputs are written
            theory=not args.no_theory, **kwargs,
        )
        text = json.dumps(res.to_dict(), sort_keys=True) if args.json else _report(res)
        if args.out is not None:
            with _sim.signals_ignored():  # a signal now would only lose the finished work's output
                save_npz(args.out, res)
    except SimulationInterrupted as exc:
        print(f"esmc: {exc}; rerun the same command with --resume to continue", file=sys.stderr)
        return _exit_code(exc)
    except KeyboardInterrupt as exc:
        kind = _kind(exc)
        print(_interrupt_message(kind, ckpt if started else None), file=sys.stderr)
        return _exit_code(exc)
    try:
        print(text)
        sys.stdout.flush()
    except OSError as exc:  # stdout closed or full: the outputs on disk are complete
        kept = f"; the results are in {args.out}" if args.out else f"; the state is kept in {ckpt} (--resume)"
        print(f"esmc: error: cannot write to stdout: {exc.strerror or exc}{kept}", file=sys.stderr)
        with contextlib.suppress(OSError):
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - so that the interpreter's final flush is quiet
        return 2
    with _sim.signals_ignored():
        if not args.keep_checkpoint:
            _ckpt.remove(ckpt)
        _STATE["finished"] = True  # a signal from here on finds the work done
    return 0


def main(argv=None) -> int:
    from ._io import one_line

    try:
        with _sigterm_as_keyboard_interrupt():
            parser = build_parser()
            args = parser.parse_args(argv)
            _STATE["argv"] = sys.argv[1:] if argv is None else list(argv)
            with warnings.catch_warnings():
                warnings.simplefilter("default")
                try:
                    if args.command == "run":
                        return run(args)
                    if args.command == "sweep":
                        return sweep(args)
                except ValueError as exc:  # bad input (CheckpointError, OutputError, SpecError too)
                    print(f"esmc: error: {one_line(exc)}", file=sys.stderr)
                    return 2
                except MemoryError:
                    print("esmc: error: out of memory (lower particles, replicas or bins)", file=sys.stderr)
                    return 2
                except OSError as exc:  # a file that became unwritable during the run
                    where = f" {exc.filename}" if getattr(exc, "filename", None) else ""
                    print(f"esmc: error: cannot write{where}: {exc.strerror or one_line(exc)}", file=sys.stderr)
                    return 2
                except RuntimeError as exc:  # non-finite results: never returned silently
                    print(f"esmc: error: {one_line(exc)}", file=sys.stderr)
                    return 1
    except KeyboardInterrupt as exc:
        if _STATE.get("finished"):
            return 0  # the signal came after everything was written: nothing was lost
        print(_interrupt_message(_kind(exc), _STATE.get("checkpoint")), file=sys.stderr)
        return _exit_code(exc)
    finally:
        _STATE.clear()
    return 0  # pragma: no cover


#: The checkpoint of the ``esmc run`` in progress (for the message of an interrupt outside the simulation).
_STATE: dict = {}


def _interrupt_message(kind, ckpt) -> str:
    if ckpt is not None and os.path.exists(ckpt):
        return (f"esmc: {kind}; the state is kept in {ckpt}: rerun the same command with --resume to continue "
                "(no results were written)")
    return f"esmc: {kind} before the simulation started; nothing to save: rerun the same command"


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
