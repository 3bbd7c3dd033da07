#!/usr/bin/env bash
# The Python package as a user installs it: `pip install --no-build-isolation .` into a temporary
# venv (Debian's setuptools and wheel, no registry), the installed module imported from outside
# the checkout, and the example notebook (examples/volcast_tour.ipynb) executed against it with
# jupyter nbconvert. pytest itself runs in the ctest suite (test python_pytest). The module is
# compiled in the CI build tree (VOLCAST_BUILD_DIR), so this step costs a link, not a build.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
py=/usr/bin/python3  # Debian's, with NumPy; a python3 first on PATH may be another
build="${VOLCAST_PYTHON_BUILD:-build/ci}"
[ -f "$build/CMakeCache.txt" ] || cmake --preset ci -G Ninja >/dev/null
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export PYDEVD_DISABLE_FILE_VALIDATION=1  # ipykernel's debugger: no frozen-modules warnings

echo "python: pip install --no-build-isolation . (into a venv)"
"$py" -m venv --system-site-packages "$work/venv"
VOLCAST_BUILD_DIR="$build" "$work/venv/bin/python" -m pip install --no-build-isolation \
  --no-index --quiet --disable-pip-version-check . >"$work/pip.log" 2>&1 || {
  cat "$work/pip.log" >&2
  exit 1
}
installed="$(cd "$work" && "$work/venv/bin/python" -c 'import volcast; print(volcast.__file__)')"
case "$installed" in
  "$work/venv/"*) echo "python: installed $installed" ;;
  *) echo "python: imported $installed, not the venv's copy" >&2; exit 1 ;;
esac

echo "python: executing examples/volcast_tour.ipynb"
"$work/venv/bin/python" -m ipykernel install --prefix "$work/venv" --name volcast-venv >/dev/null 2>&1
cp examples/volcast_tour.ipynb "$work/"
data="$(pwd)/../shared/data"
(cd "$work" && JUPYTER_PATH="$work/venv/share/jupyter" VOLCAST_SHARED_DATA="$data" \
  "$work/venv/bin/python" -m jupyter nbconvert --to notebook --execute volcast_tour.ipynb \
  --ExecutePreprocessor.kernel_name=volcast-venv --ExecutePreprocessor.timeout=600 \
  --output executed.ipynb)
"$work/venv/bin/python" - "$work/executed.ipynb" "$work/venv/" <<'PY'
import json, sys
cells = json.load(open(sys.argv[1]))["cells"]
outs = [o for c in cells if c["cell_type"] == "code" for o in c.get("outputs", [])]
pngs = sum("image/png" in o.get("data", {}) for o in outs)
text = "".join("".join(o.get("text", "")) for o in outs)
assert sys.argv[2] in text, "the notebook did not import the installed volcast"
assert pngs >= 3, f"expected at least 3 images in the executed notebook, found {pngs}"
print(f"python: notebook executed, {pngs} images")
PY
