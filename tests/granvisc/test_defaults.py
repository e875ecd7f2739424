"""granvisc's defaults: one place (granvisc.defaults), read by the CLI's run and its help text."""

import json
import re
import subprocess
import sys

from granvisc.defaults import FIG5_MIXTURE


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "granvisc.cli", *args], capture_output=True, text=True,
                          timeout=120, check=True).stdout


def test_help_defaults_are_the_defaults_the_run_uses():
    helptext = " ".join(_cli("viscosity", "--help").split())
    flags = {"mass_ratio": "--mass-ratio", "size_ratio": "--size-ratio", "x1": "--x1", "phi": "--phi",
             "alpha": "--alpha"}
    run = json.loads(_cli("viscosity", "--json"))["mixture"]
    for key, flag in flags.items():
        m = re.search(re.escape(flag) + r" [A-Z_0-9]+ .*?\(default ([^)]+)\)", helptext)
        assert m is not None, f"{flag} states no default in --help"
        # the help prints the default with %g: equal to the value the run used, to its printed digits
        assert float(m.group(1)) == float(f"{run[key]:g}"), (flag, m.group(1), run[key])
        assert run[key] == FIG5_MIXTURE[key], (key, run[key], FIG5_MIXTURE[key])
