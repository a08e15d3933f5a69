#!/usr/bin/env bash
# Bare-metal heap check of the firmware-core image (preset baremetal-check):
#   1. links the image now (a failed link fails this test, whatever the build did before);
#   2. no heap symbol is in the image: malloc and its reentrant form, the _sbrk it needs,
#      and operator new / new[] (a runtime that "fixed" the link by providing _sbrk would
#      pull malloc in, and this check sees it);
#   3. the image holds the firmware core: a symbol of each stage library is defined, so the
#      check cannot pass on an image that lost its content.
# Usage: check_core_image.sh BUILD_DIR ELF NM
set -u
build=$1 elf=$2 nm=$3
cmake --build "$build" --target firmware_core_baremetal || { echo "FAIL: the firmware core does not link"; exit 1; }
[ -s "$elf" ] || { echo "FAIL: $elf missing after the link"; exit 1; }
symbols=$("$nm" "$elf") || { echo "FAIL: $nm could not read $elf"; exit 1; }
fails=0
heap=$(printf '%s\n' "$symbols" | awk '{print $NF}' | grep -E '^(malloc|_malloc_r|calloc|_calloc_r|realloc|_realloc_r|_sbrk|_sbrk_r|_Znwj|_Znaj|_Znwm|_Znam|_ZnwjRKSt9nothrow_t|_ZnajRKSt9nothrow_t)$')
if [ -n "$heap" ]; then
  echo "FAIL: heap symbols in the image: $(echo $heap)"
  fails=1
fi
demangled=$("$nm" -C --defined-only "$elf")
for needed in 'walkreach::tables::TableView::parse' 'walkreach::model::rnea' 'walkreach::wpg::tick' \
              'walkreach::control::Controller::tick' 'walkreach::primitives::synthesize_tick' 'walkreach::crc32' \
              'walkreach::planner::plan_goal'; do
  printf '%s\n' "$demangled" | grep -qF "$needed" || { echo "FAIL: $needed is not in the image"; fails=1; }
done
[ $fails -eq 0 ] && echo "firmware core image: links, no heap symbol, every stage present"
exit $fails
