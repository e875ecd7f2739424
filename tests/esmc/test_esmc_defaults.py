"""One set of defaults (esmc.defaults): the API signatures, ``esmc run``/``esmc sweep`` and their help texts agree.

No simulation runs here: ``esmc.simulate`` is replaced by a recorder, so the test is fast.
"""

from __future__ import annotations

import inspect
import re

import pytest

import esmc
import esmc.api as A
import esmc.cli as cli
import esmc.defaults as D
import esmc.sweep as S
import granvisc.defaults as GD

pytestmark = [pytest.mark.esmc]


class _Called(Exception):
    pass


def _run_kwargs(monkeypatch, tmp_path, argv=()):
    """The keyword arguments ``esmc run ARGV`` passes to esmc.simulate (and its mixture)."""
    seen = {}

    def fake(mix, **kw):
        seen.update(kw, mixture=mix)
        raise _Called

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(A, "simulate", fake)
    with pytest.raises(_Called):
        cli.run(cli.build_parser().parse_args(["run", *argv]))
    return seen


def _help_defaults(parser):
    """{dest: the text after 'default' in each option's help} (argparse's %-expansion applied)."""
    out = {}
    fmt = parser._get_formatter()
    for act in parser._actions:
        if not act.help or act.help == "==SUPPRESS==":
            continue
        text = fmt._expand_help(act)
        m = re.search(r"\(default:? ([^)]*)\)\s*$", text)
        if m:
            out[act.dest] = m.group(1).strip()
    return out


def _run_parser():
    p = cli.build_parser()
    sub = next(a for a in p._actions if a.__class__.__name__ == "_SubParsersAction")
    return sub.choices["run"], sub.choices["sweep"]


def test_simulate_signature_reads_the_defaults_module():
    sig = inspect.signature(esmc.simulate).parameters
    for k, v in D.RUN.items():
        assert sig[k].default == v, k
    assert sig["checkpoint_every"].default == D.CHECKPOINT_EVERY
    blk = inspect.signature(A.simulate_block).parameters
    for k, v in D.RUN.items():
        if k in blk:
            assert blk[k].default == v, k
    assert esmc.DEFAULTS is D.RUN and A.TARGET_BINS == D.BINS


def test_sweep_defaults_are_the_run_defaults():
    for k in ("particles", "replicas", "duration", "burn_in", "h", "estimator"):
        assert S.DEFAULT_SETTINGS[k] == D.RUN[k], k
    assert tuple(S.DEFAULT_SETTINGS["shear"]) == tuple(D.RUN["shear"])


def test_the_default_mixture_is_granvisc_fig5_mixture():
    assert D.MIXTURE == GD.FIG5_MIXTURE
    # Fig. 5 of the paper: m1/m2 = 4, sigma1/sigma2 = 1, x1 = 1/2, curves alpha = 0.9, 0.8, 0.7
    assert GD.FIG5_MIXTURE["mass_ratio"] == 4.0 and GD.FIG5_MIXTURE["size_ratio"] == 1.0
    assert GD.FIG5_MIXTURE["x1"] == 0.5 and GD.FIG5_MIXTURE["alpha"] in (0.9, 0.8, 0.7)


def test_esmc_run_uses_the_module_defaults(monkeypatch, tmp_path):
    kw = _run_kwargs(monkeypatch, tmp_path)
    for k, v in D.RUN.items():
        got = kw[k]
        assert (tuple(got) if isinstance(got, list) else got) == v, k
    assert kw["checkpoint_every"] == D.CHECKPOINT_EVERY
    mix = kw["mixture"]
    assert list(mix.masses) == [D.MIXTURE["mass_ratio"], 1.0] and float(mix.phi) == D.MIXTURE["phi"]
    assert float(mix.alpha_ij.ravel()[0]) == D.MIXTURE["alpha"] and list(mix.fractions) == [D.MIXTURE["x1"]] * 2


def test_every_help_default_is_what_the_run_uses(monkeypatch, tmp_path):
    run_p, sweep_p = _run_parser()
    helps = _help_defaults(run_p)
    kw = _run_kwargs(monkeypatch, tmp_path)
    used = dict(kw, mass_ratio=D.MIXTURE["mass_ratio"], size_ratio=D.MIXTURE["size_ratio"], x1=D.MIXTURE["x1"],
                phi=D.MIXTURE["phi"], alpha=D.MIXTURE["alpha"])
    checked = 0
    for dest, text in helps.items():
        if dest in ("threads", "progress", "measure", "max_steps", "checkpoint"):
            continue  # "all of them", "when stderr is a terminal", ...: not a value
        assert text == cli._g(used[dest]), (dest, text, used[dest])
        checked += 1
    assert checked >= 12  # mass_ratio size_ratio x1 phi alpha particles replicas seed shear duration burn_in h ...
    # sweep: its help names the run defaults (its argparse default is None: a spec may set them)
    for dest, text in _help_defaults(sweep_p).items():
        if dest in D.RUN:
            assert text == cli._g(D.RUN[dest]), (dest, text)
