#!/usr/bin/env bash
# `cmake --install` into a temporary prefix gives a working vibrobed: bin/vibrobed, the schemas,
# the pipelines with their packings (and the Python package when the tree has one). The prefix is
# then moved elsewhere and the binary run from an unrelated folder, so neither the prefix nor the
# working directory can be what makes it work; and the installed schemas are shown to be the ones
# read (one removed from the installed copy breaks `check` while the source tree still has it), so
# the build-tree path compiled into the binary does not matter.
#   install_prefix.sh CMAKE BUILD_DIR SOURCE_DIR
set -u
cmake="$1"; build="$2"; src="$3"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
unset VIBROBED_SCHEMA_DIR

"$cmake" --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1 ||
  { cat "$work/install.log"; fail "cmake --install $build --prefix $work/prefix"; }

# What was installed, against the source tree.
p="$work/prefix"
[ -x "$p/bin/vibrobed" ] || fail "no executable $p/bin/vibrobed"
diff -r "$src/schemas" "$p/share/vibrobed/schemas" || fail "installed schemas differ from $src/schemas"
diff -r "$src/pipelines" "$p/share/vibrobed/pipelines" || fail "installed pipelines differ from $src/pipelines"
[ -f "$p/share/vibrobed/pipelines/dem/packings/peer_scene.h5" ] || fail "the peer scene's packing is not installed"
[ -f "$p/share/doc/vibrobed/CASE.md" ] || fail "docs/CASE.md is not installed"
if [ -d "$src/python/vibrobed" ]; then
  diff -r -x __pycache__ -x '*.pyc' "$src/python/vibrobed" "$p/share/vibrobed/python/vibrobed" ||
    fail "installed Python package differs from $src/python/vibrobed"
  python_found=yes
else
  [ ! -e "$p/share/vibrobed/python" ] || fail "a python folder was installed though the tree has none"
  python_found=no
fi

# Move the prefix and work from a folder that has nothing to do with either tree.
mv "$p" "$work/moved"
q="$work/moved"
mkdir "$work/elsewhere" && cd "$work/elsewhere" || fail "cannot make a working folder"
for pipeline in mini/method4.yaml dem/peer_scene.yaml; do
  out=$("$q/bin/vibrobed" check "$q/share/vibrobed/pipelines/$pipeline" 2>&1); rc=$?
  [ $rc = 0 ] || { echo "$out"; fail "installed vibrobed check $pipeline exited $rc"; }
  grep -q ": OK (" <<<"$out" || { echo "$out"; fail "check $pipeline did not report OK"; }
  echo "installed: $(grep ': OK (' <<<"$out")"
done
[ -z "$(ls -A "$work/elsewhere")" ] || fail "check wrote into the working folder: $(ls -A "$work/elsewhere")"

if [ $python_found = yes ]; then
  py=""
  for c in python3 /usr/bin/python3; do
    if command -v "$c" >/dev/null && "$c" -c "import h5py, numpy" 2>/dev/null; then py="$c"; break; fi
  done
  [ -n "$py" ] || fail "no Python with h5py and numpy (tried python3, /usr/bin/python3)"
  where=$(PYTHONPATH="$q/share/vibrobed/python" "$py" -c "import vibrobed, os; print(os.path.realpath(vibrobed.__file__))") ||
    fail "the installed Python package does not import"
  case "$where" in "$(realpath "$q")"/*) echo "installed: import vibrobed -> $where" ;;
    *) fail "import vibrobed found $where, not the installed package" ;; esac
fi

# The installed schemas are the ones read: without the installed motion/shaker schema, check fails
# and names the installed file, although $src/schemas still holds it.
rm "$q/share/vibrobed/schemas/components/motion.shaker.json" || fail "no installed motion.shaker.json"
out=$("$q/bin/vibrobed" check "$q/share/vibrobed/pipelines/mini/method4.yaml" 2>&1); rc=$?
[ $rc = 2 ] || { echo "$out"; fail "check without the installed shaker schema exited $rc, expected 2"; }
grep -qF "$q/share/vibrobed/schemas/components/motion.shaker.json" <<<"$out" ||
  { echo "$out"; fail "the error does not name the installed schema file"; }
echo "installed: with the installed shaker schema removed, check exits 2 naming it"

# VIBROBED_SCHEMA_DIR still overrides the installed schemas.
out=$(VIBROBED_SCHEMA_DIR="$work/no-schemas" "$q/bin/vibrobed" check "$q/share/vibrobed/pipelines/mini/method4.yaml" 2>&1); rc=$?
[ $rc = 2 ] && grep -qF "$work/no-schemas/" <<<"$out" ||
  { echo "$out"; fail "VIBROBED_SCHEMA_DIR did not override (exit $rc)"; }
echo "install prefix: passed"
