#!/usr/bin/env bash
# The firmware rules check must flag every fixture line marked "expect", nothing else, and
# pass on the real firmware tree.
set -u
check=$1 fixture=$2 firmware=$3
expected=$(grep -Hn '// expect' "$fixture"/*.cpp | cut -d: -f2 | sort -n | tr '\n' ' ')
flagged=$(bash "$check" "$fixture" | sed -E 's/^firmware rule violated: [^:]+:([0-9]+):.*/\1/' | sort -nu | tr '\n' ' ')
if [ "$expected" != "$flagged" ]; then
  echo "fixture lines expected to be flagged: $expected"
  echo "fixture lines flagged:                $flagged"
  exit 1
fi
echo "rules check flags all $(echo $expected | wc -w) known violations and nothing else"
if ! bash "$check" "$firmware"; then
  echo "firmware/ violates the rules (above)"
  exit 1
fi
echo "firmware/ is clean"
