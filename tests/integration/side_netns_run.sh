#!/bin/sh
# Runs a command in its own network namespace with only `lo` up and the LCM
# multicast route, so an LCM test never sees (or disturbs) other tests,
# vehicles or machines. As root: a plain network namespace (the command keeps
# root's real-time rights, so tandem-rt gets SCHED_FIFO); otherwise a user
# namespace (Debian 12 allows it unprivileged; no real-time rights inside).
if [ "$(id -u)" = 0 ]; then
  exec unshare -n sh -c 'ip link set lo up && ip route add 239.0.0.0/8 dev lo && exec "$@"' netns "$@"
fi
exec unshare -rn sh -c 'ip link set lo up && ip route add 239.0.0.0/8 dev lo && exec "$@"' netns "$@"
