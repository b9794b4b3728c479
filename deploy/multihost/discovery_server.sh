#!/usr/bin/env bash
# Starts a Fast DDS Discovery Server (server id 0, the id every lcerl role assumes) on this machine, in the
# foreground. Roles on any machine then join with --discovery-server IP:PORT (or dds.discovery_server in the
# config); nothing else in a config names a host. docs/deploy.md walks through a run across machines.
#   deploy/multihost/discovery_server.sh [IP [PORT]]    (defaults: the first address of `hostname -I`, 11811)
set -euo pipefail
ip="${1:-$(hostname -I | awk '{print $1}')}"
port="${2:-11811}"
if [[ -z "$ip" ]]; then
  echo "discovery_server.sh: no IP address given and none found with 'hostname -I'" >&2
  exit 2
fi
if ! command -v fastdds >/dev/null; then
  echo "discovery_server.sh: 'fastdds' not found (Debian: apt-get install fastdds-tools)" >&2
  exit 1
fi
echo "discovery server on ${ip}:${port}; roles join with --discovery-server ${ip}:${port}" >&2
exec fastdds discovery -i 0 -l "$ip" -p "$port"
