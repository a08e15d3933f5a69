#!/usr/bin/env bash
# Fails (exit 1) if the given firmware tree uses the heap, allocating standard containers,
# iostreams, exceptions, RTTI or dynamic-size Eigen types. Run on every build
# (target check_firmware_rules) and as a unit test, which also feeds it a tree of known
# violations (tests/unit/firmware_rules_fixture) to prove it catches them.
# A line may opt out with the comment "// alloc-ok: <reason>" (none does today).
set -u
root=${1:?usage: check-firmware-rules.sh FIRMWARE_DIR}

# pattern<TAB>what it is
rules=$(cat <<'RULES'
std::(vector|string|basic_string|function|map|multimap|set|multiset|unordered_map|unordered_set|list|forward_list|deque|shared_ptr|unique_ptr|make_shared|make_unique|stringstream|ostringstream|istringstream|any|regex)\b	allocating standard library type
#include[[:space:]]*<(iostream|sstream|fstream|vector|string|functional|map|set|unordered_map|unordered_set|list|deque|memory|regex|any)>	header of an allocating or iostream facility
\b(malloc|calloc|realloc|aligned_alloc|posix_memalign|strdup)[[:space:]]*\(	C heap allocation
(^|[^_[:alnum:]])new[[:space:]]+[[:alpha:]_:]	new-expression
(^|[^_[:alnum:]])delete([[:space:]]|\[)	delete-expression
\b(throw|try|catch)\b	exception
\b(dynamic_cast|typeid)\b	RTTI
\b(Matrix|Vector|RowVector|Array)X[dfic]?\b|\b(Matrix|Array)[0-9]X[dfi]\b|\b(Matrix|Array)X[0-9][dfi]\b	dynamic-size Eigen type
RULES
)

status=0
# Strip // comments and string literals once per file (prose must not trigger a rule), into
# a mirror tree; then one grep per rule over the whole mirror.
mirror=$(mktemp -d)
trap 'rm -rf "$mirror"' EXIT
while IFS= read -r -d '' file; do
  mkdir -p "$mirror$(dirname "$file")"
  sed -e 's://.*$::' -e 's/"[^"]*"/""/g' "$file" > "$mirror$file"
done < <(find "$(realpath "$root")" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' -o -name '*.cc' \) -print0 | sort -z)

report() {  # report FILE LINE WHAT
  local file=$1 line=$2 what=$3 text
  text=$(sed -n "${line}p" "$file")
  case "$text" in *alloc-ok:*) return ;; esac
  echo "firmware rule violated: $file:$line: $what: $(echo "$text" | sed 's/^[[:space:]]*//')"
  status=1
}

while IFS=$'\t' read -r pattern what; do
  while IFS= read -r hit; do
    [ -z "$hit" ] && continue
    rest=${hit#"$mirror"}
    file=${rest%%:*}
    rest=${rest#*:}
    report "$file" "${rest%%:*}" "$what"
  done < <(grep -rnE -- "$pattern" "$mirror" || true)
done <<< "$rules"

# Eigen template argument lists that mention Dynamic must give the compile-time maxima
# (Matrix<Scalar, Rows, Cols, Options, MaxRows, MaxCols>: five commas).
while IFS= read -r hit; do
  [ -z "$hit" ] && continue
  rest=${hit#"$mirror"}
  file=${rest%%:*}
  rest=${rest#*:}
  line=${rest%%:*}
  args=${rest#*:}
  commas=${args//[^,]/}
  [ ${#commas} -lt 5 ] && report "$file" "$line" "dynamic-size Eigen type without compile-time maxima"
done < <(grep -rnoE '<[^<>]*Dynamic[^<>]*>' "$mirror" || true)
exit $status
