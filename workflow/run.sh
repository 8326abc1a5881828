#!/usr/bin/env bash
# The study's entry points (README.md):
#   bash workflow/run.sh reproduce [snakemake args]   build the whole study and its report
#   bash workflow/run.sh test [pytest args]           run the test suite
#   bash workflow/run.sh sample IMAGE --pixel-size M [options] [-- snakemake args]
#                                                     add an image to config/samples.yaml and
#                                                     build its comparison (README: Your own
#                                                     sample; options: python -m
#                                                     porescale.add_sample --help)
#   bash workflow/run.sh setup                        only create or update .venv
# Each creates the virtual environment .venv if it is missing and (re)installs the project and
# its pinned dependencies whenever pyproject.toml changed since the last install.
set -euo pipefail
caller_dir=$PWD
cd "$(dirname "$0")/.."

python_bin=${PYTHON:-python3}
venv=.venv
if [ ! -x "$venv/bin/python" ]; then
  if ! "$python_bin" -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
    echo "error: need Python >= 3.11 as '$python_bin' (set PYTHON=/path/to/python3.11)" >&2
    exit 2
  fi
  echo "creating $venv with $("$python_bin" --version)" >&2
  "$python_bin" -m venv "$venv"
fi
stamp="$venv/.project-install-stamp"
wanted=$(sha256sum pyproject.toml | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$wanted" ]; then
  echo "installing the project and its dependencies into $venv" >&2
  "$venv/bin/python" -m pip install --quiet --upgrade pip
  "$venv/bin/python" -m pip install --quiet -e '.[test]'
  echo "$wanted" > "$stamp"
fi
export PATH="$PWD/$venv/bin:$PATH"

command=${1:-}
shift || true
case "$command" in
  reproduce)
    exec snakemake --cores "${CORES:-2}" "$@"
    ;;
  test)
    exec python -m pytest "$@"
    ;;
  sample)
    # the image path as the caller gave it, from where they are
    if [ $# -lt 1 ]; then
      python -m porescale.add_sample --help >&2
      exit 2
    fi
    image=$1
    shift
    case "$image" in
      /*) ;;
      *) image="$caller_dir/$image" ;;
    esac
    options=()
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do
      options+=("$1")
      shift
    done
    [ $# -gt 0 ] && shift
    name=$(python -m porescale.add_sample "$image" "${options[@]}")
    echo "added sample '$name' to config/samples.yaml; building target sample_$name" >&2
    snakemake --cores "${CORES:-2}" "sample_$name" "$@"
    echo "report: results/samples/$name/report.html" >&2
    ;;
  setup)
    ;;
  *)
    echo "usage: bash workflow/run.sh reproduce [snakemake args] | test [pytest args] |" \
      "sample IMAGE --pixel-size M [options] | setup" >&2
    exit 2
    ;;
esac
