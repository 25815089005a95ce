#!/usr/bin/env bash
# The repository is self-contained: no file in it points outside it to the shared folder that sat
# beside the first checkouts (the case notes now live in docs/CASE.md, the peer scene's packing in
# pipelines/dem/packings/). A clone anywhere must build and pass without that folder, so any path
# into it, relative (dot-dot slash shared) or absolute (under /work), fails this test.
#   self_contained.sh SOURCE_DIR
set -u
src="$1"
# Written so that this file does not match itself.
pattern='([.][.]/+shared|/work/+shared)(/|\b)'

# The files of the repository: tracked ones and new ones git does not ignore; without git (a source
# tarball), every file outside build folders.
list_files() {
  if git -C "$src" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git -C "$src" ls-files -z --cached --others --exclude-standard
  else
    (cd "$src" && find . -path ./.git -prune -o -path './build*' -prune -o -path ./results -prune -o -type f -print0)
  fi
}

# The check must see what it looks for: a planted reference is found, a clean file passes.
probe=$(mktemp -d); trap 'rm -rf "$probe"' EXIT
printf 'see ../%s/paper/CASE.md\n' shared >"$probe/bad.md"
printf 'std::make_shared<T>(); a shared file system\n' >"$probe/good.md"
grep -EIq "$pattern" "$probe/bad.md" || { echo "FAIL: the pattern misses a planted reference"; exit 1; }
! grep -EIq "$pattern" "$probe/good.md" || { echo "FAIL: the pattern flags an innocent line"; exit 1; }

hits=$(cd "$src" && list_files | xargs -0 -r grep -EIn "$pattern" -- 2>/dev/null)
count=$(cd "$src" && list_files | tr -cd '\0' | wc -c)
if [ -n "$hits" ]; then
  echo "FAIL: files that point outside the repository (use docs/CASE.md or data in the repository):"
  echo "$hits"
  exit 1
fi
echo "layers self_contained: $count files, none refers to a shared folder outside the repository"
