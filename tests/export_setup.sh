# Sourced by the export tests (export_*.sh), which all take MICROGA
# SOURCE_DIR: names them microga and src, the fixtures data, makes a scratch
# directory work (removed on exit) the working directory, and finds python.
microga=$1
src=$2
data=$src/tests/data/export
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
py=/usr/bin/python3
[[ -x $py ]] || py=python3
# the robot-program checks import tests/export_calls.py, without leaving
# bytecode in the source tree
export PYTHONPATH=$src/tests PYTHONDONTWRITEBYTECODE=1
