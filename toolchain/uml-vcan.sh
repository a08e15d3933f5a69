#!/usr/bin/env bash
# Runs a command inside User-Mode Linux with virtual CAN links, for tests that need
# SocketCAN on a host kernel without CAN support.
#
#   toolchain/uml-vcan.sh [--links N] [--mem SIZE] [--timeout SECONDS] -- COMMAND [ARGS...]
#
# Boots Debian's linux.uml with the host filesystem as root (hostfs, read-write), loads
# can, can-raw, can-dev and vcan from the UML modules folder with busybox insmod, creates
# vcan0..vcan(N-1), runs COMMAND in the current directory with the current PATH, prints its
# output, halts, and exits with COMMAND's exit status (124 on timeout, 125 if the guest
# could not run it).
set -euo pipefail

links=1
mem=768M
timeout_s=300
while [ $# -gt 0 ]; do
  case "$1" in
    --links) links=$2; shift 2 ;;
    --mem) mem=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "uml-vcan: unknown option $1" >&2; exit 2 ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: uml-vcan.sh [--links N] [--mem SIZE] [--timeout S] -- COMMAND [ARGS...]" >&2; exit 2; }

kernel=$(command -v linux.uml || true)
[ -n "$kernel" ] || { echo "uml-vcan: linux.uml not found (package user-mode-linux; run toolchain/install-deps.sh)" >&2; exit 125; }
modules_root=/usr/lib/uml/modules
kversion=$(ls "$modules_root" | sort -V | tail -n 1)
mods=$modules_root/$kversion/kernel
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  [ -f "$mods/$m" ] || { echo "uml-vcan: missing module $mods/$m" >&2; exit 125; }
done
busybox=$(command -v busybox || true)
[ -n "$busybox" ] || { echo "uml-vcan: busybox not found (package busybox-static)" >&2; exit 125; }
ip_tool=$(command -v ip || echo /usr/sbin/ip)

work=$(mktemp -d /tmp/uml-vcan.XXXXXX)
trap 'rm -rf "$work"' EXIT
# The command, quoted for the guest shell.
quoted=""
for a in "$@"; do quoted+=" $(printf '%q' "$a")"; done

# The caller's WALKREACH_* variables reach the test inside (for example WALKREACH_STORY_DIR,
# WALKREACH_VCAN_STRICT_TIMING): the guest starts with an empty environment.
passed_env=""
for v in $(compgen -e | grep '^WALKREACH_' || true); do passed_env+="export $v=$(printf '%q' "${!v}")"$'\n'; done

cat > "$work/init" <<INIT
#!/bin/bash
# PID 1 inside UML.
export PATH=$(printf '%q' "$PATH")
$passed_env
export HOME=/root
export UML_VCAN_LINKS=$links
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t tmpfs tmpfs /run 2>/dev/null || true
mount -t tmpfs tmpfs /dev/shm 2>/dev/null || true
{
  for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
    $busybox insmod $mods/\$m || echo "uml-vcan: insmod \$m failed"
  done
  $ip_tool link set lo up
  for i in \$(seq 0 \$(($links - 1))); do
    $ip_tool link add dev vcan\$i type vcan && $ip_tool link set up vcan\$i
  done
} > $work/setup.log 2>&1
cd $(printf '%q' "$PWD")
($quoted) > $work/output 2>&1 < /dev/null
echo \$? > $work/rc
sync
$busybox poweroff -f
INIT
chmod +x "$work/init"

set +e
timeout --kill-after=10 "$timeout_s" "$kernel" mem="$mem" root=/dev/root rootfstype=hostfs rootflags=/ rw \
  init="$work/init" con=null con0=null quiet > "$work/kernel.log" 2>&1 < /dev/null
kernel_status=$?
set -e

[ -s "$work/output" ] && cat "$work/output"
if [ -f "$work/rc" ]; then
  exit "$(cat "$work/rc")"
fi
if [ "$kernel_status" -eq 124 ]; then
  echo "uml-vcan: timed out after ${timeout_s}s" >&2
  exit 124
fi
echo "uml-vcan: the guest did not run the command (kernel exit $kernel_status)" >&2
cat "$work/setup.log" "$work/kernel.log" >&2 2>/dev/null | tail -n 30
exit 125
