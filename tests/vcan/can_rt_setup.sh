# Sourced by the CAN vcan tests inside User-Mode Linux: real-time set-up of the guest.
# vcan hands every frame to the receivers through the network backlog (netif_rx), which
# ksoftirqd drains. With the controller and the virtual drives at SCHED_FIFO, a normal
# priority ksoftirqd starves, the 1000-packet backlog overflows and frames vanish without
# any socket counter seeing them. As on an RT robot computer: softirqs above the control
# loop, and a deep backlog.
echo 100000 > /proc/sys/net/core/netdev_max_backlog 2>/dev/null || true
for pid in $(pgrep ksoftirqd 2>/dev/null); do chrt -f -p 80 "$pid" > /dev/null 2>&1 || true; done
# No real-time throttling. By default Linux lets real-time tasks run 950 ms of every second
# and then stops them for 50 ms. In UML the controller, the virtual robot (the ODE robot's
# periods) and ksoftirqd, every system call a trip through the ptrace-based kernel, reach
# that quota: measured, one tick period of 49-60 ms every 1.000 s (p99.9 56 ms in
# vcan_can_closed_loop; 9.7 ms at most once disabled). An RT robot computer runs its control
# loop unthrottled too.
echo -1 > /proc/sys/kernel/sched_rt_runtime_us 2>/dev/null || echo "note: real-time throttling stays on"
softnet_dropped() {  # frames dropped from the backlog since boot (column 2, hex, per CPU)
  local total=0
  while read -r _ dropped _; do total=$((total + 16#$dropped)); done < /proc/net/softnet_stat
  echo $total
}
