#!/usr/bin/env bash
# Build the book into book/_build/html.
#
#   bash book/build.sh                 # the build CI runs: every notebook executed,
#                                      # any warning or failing cell fails it
#   bash book/build.sh --rerun-esmc    # first rerun the ESMC sweeps (slow), then build
#
# Extra arguments go to `jupyter-book build`.  The build is always from scratch (--all):
# an incremental Sphinx build does not repeat the warnings of unchanged pages.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"

rerun=0
args=()
for a in "$@"; do
  case "$a" in
    --rerun-esmc) rerun=1 ;;
    *) args+=("$a") ;;
  esac
done

if [ "$rerun" = 1 ]; then
  python "$here/scripts/esmc_sweeps.py" --overwrite  # asked to recompute the data: replace the files
fi

# matplotlib prints a notice to stderr the first time it builds its font cache; build it
# here so that the notice cannot land in a notebook cell (stderr in a cell fails the build).
python -c "import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot"
# debugpy's "frozen modules" notice from the kernel process is noise, not a warning.
export PYDEVD_DISABLE_FILE_VALIDATION=1

exec jupyter-book build "$here" --all -W -n --keep-going ${args[@]+"${args[@]}"}
