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
while IFS= read -r -d '' file; do
  # strip // comments and string literals so that prose does not trigger a rule
  stripped=$(sed -e 's://.*$::' -e 's/"[^"]*"/""/g' "$file")
  while IFS=$'\t' read -r pattern what; do
    hits=$(printf '%s\n' "$stripped" | grep -nE -- "$pattern" || true)
    [ -z "$hits" ] && continue
    while IFS= read -r hit; do
      line=${hit%%:*}
      grep -q 'alloc-ok:' <(sed -n "${line}p" "$file") && continue
      echo "firmware rule violated: $file:$line: $what: $(sed -n "${line}p" "$file" | sed 's/^[[:space:]]*//')"
      status=1
    done <<< "$hits"
  done <<< "$rules"
  # Eigen template argument lists that mention Dynamic must give the compile-time maxima
  # (Matrix<Scalar, Rows, Cols, Options, MaxRows, MaxCols>: five commas).
  while IFS= read -r hit; do
    [ -z "$hit" ] && continue
    line=${hit%%:*}
    args=${hit#*:}
    commas=${args//[^,]/}
    if [ ${#commas} -lt 5 ] && ! sed -n "${line}p" "$file" | grep -q 'alloc-ok:'; then
      echo "firmware rule violated: $file:$line: dynamic-size Eigen type without compile-time maxima: $(sed -n "${line}p" "$file" | sed 's/^[[:space:]]*//')"
      status=1
    fi
  done < <(printf '%s\n' "$stripped" | grep -noE '<[^<>]*Dynamic[^<>]*>' || true)
done < <(find "$root" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' -o -name '*.cc' \) -print0 | sort -z)
exit $status
