#!/bin/sh
# Runs a command in its own network namespace with only `lo` up and the LCM
# multicast route, so an LCM test never sees (or disturbs) other tests,
# vehicles or machines. Needs unprivileged user namespaces (Debian 12 default)
# or root.
exec unshare -rn sh -c 'ip link set lo up && ip route add 239.0.0.0/8 dev lo && exec "$@"' netns "$@"
