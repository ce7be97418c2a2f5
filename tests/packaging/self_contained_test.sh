#!/usr/bin/env bash
# The repository stands on its own: no file refers to a path outside it.
#   * a relative path ("../x/y") in any file, resolved from that file's folder, stays inside the
#     repository;
#   * every relative link of the documentation ("](path)") names a file that exists;
#   * nothing names the design folder the project was started from ("../shared") or this
#     machine's work folders.
# Usage: self_contained_test.sh SOURCE_DIR
set -euo pipefail
root=$(realpath "$1")
cd "$root"

if [ -d .git ] && command -v git >/dev/null 2>&1; then
    mapfile -t files < <(git ls-files)
else
    mapfile -t files < <(find . -path ./build -prune -o -type f -print | sed 's|^\./||')
fi

failures=0
fail() {
    echo "self-contained: $*" >&2
    failures=$((failures + 1))
}

for file in "${files[@]}"; do
    [ -f "$file" ] || continue
    # Text files only (grep -I skips binary ones); the fuzz corpus is arbitrary bytes.
    case "$file" in tests/fuzz/corpus/* | tests/fuzz/regressions/* | tests/packaging/self_contained_test.sh) continue ;; esac
    if grep -nIE '\.\./shared|/work/(main|shared)' "$file" >/tmp/self-contained.$$ 2>/dev/null; then
        while IFS= read -r hit; do fail "$file:$hit: names a folder outside the repository"; done \
            </tmp/self-contained.$$
    fi
    folder=$(dirname "$file")
    while IFS= read -r hit; do
        [ -n "$hit" ] || continue
        line=${hit%%:*}
        path=${hit#*:}
        resolved=$(realpath -m "$folder/$path")
        case "$resolved" in
            "$root" | "$root"/*) ;;
            *) fail "$file:$line: '$path' leads outside the repository" ;;
        esac
    done < <(grep -noIE '(\.\./)+[A-Za-z0-9_.-][A-Za-z0-9_./-]*' "$file" 2>/dev/null || true)
    case "$file" in
        *.md)
            while IFS= read -r hit; do
                [ -n "$hit" ] || continue
                line=${hit%%:*}
                target=${hit#*:](}
                target=${target%)}
                target=${target%%#*}
                case "$target" in http://* | https://* | mailto:* | "") continue ;; esac
                [ -e "$folder/$target" ] || fail "$file:$line: link to '$target', which does not exist"
            done < <(grep -noE '\]\([^) ]+\)' "$file" || true)
            ;;
    esac
done
rm -f /tmp/self-contained.$$

if [ "$failures" -gt 0 ]; then
    echo "self-contained: $failures reference(s) outside the repository" >&2
    exit 1
fi
echo "self-contained: ${#files[@]} files, no reference outside the repository"
