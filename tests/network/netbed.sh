# SPDX-License-Identifier: Apache-2.0
# The two-host test bed on one machine (sourced by tests/network/case.sh; bash).
#
# Two network namespaces, "board" and "ground", with names unique to the run, joined by one
# veth pair; addresses from the documentation range only (RFC 5737: board 192.0.2.1, ground
# 192.0.2.2, /24); no default route, IPv6 off, so nothing has a way out of the pair. In each
# namespace an nftables table `acsnet` (family inet):
#   output: oif lo accepted (a process talking to itself); oif veth to 192.0.2.0/24 or to the
#           multicast range counted (counter tx) and accepted; anything else counted (counter
#           escaped) and dropped: must stay 0
#   input:  from the veth counted (counter rx), then chain `fault`
# A fault is a rule in chain `fault` of the *receiving* namespace: the packet has left the
# sender and is lost on the way, as on a wire (a rule on the sender's output hook would make
# its sendmsg() fail with EPERM, which the sender sees and Cyclone acts on). What the rules
# drop is counted in the named counter `dropped` (it outlives the rules). SIDE below is the
# sending side: board -> ground carries the torques, the task's health and acknowledgements;
# ground -> board the samples.
#   nb_loss SIDE PERCENT     numgen random: drop PERCENT % (0.1 % steps) of what SIDE sends
#   nb_block SIDE            drop everything SIDE sends (a partition, one direction)
#   nb_clear SIDE            remove the fault rules on what SIDE sends
#   nb_rate SIDE RATE ...    tbf on SIDE's veth (its own interface is the bottleneck: a full
#                            queue is seen by the sender as ENOBUFS); nb_unrate SIDE
#   nb_link SIDE up|down     SIDE's interface itself
#   nb_netem_probe           0 if this kernel has the netem qdisc (delay, jitter), else 1
# Every command is bounded; nb_down removes both namespaces (and with them the veth and the
# rules) and is safe to call any number of times, also after a partial nb_up.

NB_ADDR_BOARD=192.0.2.1
NB_ADDR_GROUND=192.0.2.2

# Why this machine cannot host the bed ("" if it can): needs root (CAP_NET_ADMIN), ip netns.
nb_unavailable_reason() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "not root (creating network namespaces needs CAP_NET_ADMIN)"
    return
  fi
  if ! command -v ip >/dev/null 2>&1; then
    echo "no 'ip' command (iproute2)"
    return
  fi
  local probe="acs-probe-$$-$RANDOM" out
  if ! out=$(ip netns add "$probe" 2>&1); then
    echo "'ip netns add' fails: $out"
    return
  fi
  ip netns del "$probe" 2>/dev/null || true
  echo ""
}

# nb_up ID: creates the bed; sets NB_BOARD, NB_GROUND (namespaces), NB_IF_BOARD, NB_IF_GROUND.
nb_up() {
  local id=$1
  NB_BOARD="acs-$id-board"
  NB_GROUND="acs-$id-ground"
  # Interface names are at most 15 characters: a short hash of the id.
  local h
  h=$(printf '%s' "$id" | md5sum | cut -c1-8)
  NB_IF_BOARD="acb$h"
  NB_IF_GROUND="acg$h"
  ip netns add "$NB_BOARD" || return 1
  ip netns add "$NB_GROUND" || return 1
  ip link add "$NB_IF_BOARD" netns "$NB_BOARD" type veth peer name "$NB_IF_GROUND" netns "$NB_GROUND" || return 1
  local side ns ifc addr
  for side in board ground; do
    ns=$(nb_ns "$side")
    ifc=$(nb_if "$side")
    addr=$(nb_addr "$side")
    ip netns exec "$ns" sysctl -q -w net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1 >/dev/null || return 1
    ip -n "$ns" link set lo up || return 1
    ip -n "$ns" addr add "$addr/24" dev "$ifc" || return 1
    ip -n "$ns" link set "$ifc" up || return 1
    # Multicast (SPDP of the multicast profile) leaves by the veth, nowhere else.
    ip -n "$ns" route add 224.0.0.0/4 dev "$ifc" || return 1
    ip netns exec "$ns" nft -f - <<EOF || return 1
table inet acsnet {
  counter tx {}
  counter rx {}
  counter escaped {}
  counter dropped {}
  chain fault {
  }
  chain out {
    type filter hook output priority 0; policy accept;
    oifname "lo" accept
    oifname "$ifc" ip daddr { 192.0.2.0/24, 224.0.0.0/4 } counter name tx accept
    counter name escaped drop
  }
  chain in {
    type filter hook input priority 0; policy accept;
    iifname "$ifc" counter name rx goto fault
  }
}
EOF
  done
}

# Namespaces of beds whose case.sh is gone without cleaning up (killed with SIGKILL, e.g. by a
# ctest timeout): named acs-n<pid in hex>x..., removed when that process no longer exists and
# nothing runs in them. Beds of live runs (other users, parallel cases) are left alone.
nb_sweep_orphans() {
  local ns pid
  for ns in $(ip netns list 2>/dev/null | awk '{ print $1 }' | grep -E '^acs-n[0-9a-f]+x[0-9a-f]+-(board|ground)$'); do
    pid=$((16#$(echo "$ns" | sed -E 's/^acs-n([0-9a-f]+)x.*/\1/')))
    if ! kill -0 "$pid" 2>/dev/null && [ -z "$(ip netns pids "$ns" 2>/dev/null)" ]; then
      ip netns del "$ns" 2>/dev/null && echo "netbed: removed $ns (its run, pid $pid, is gone)" >&2
    fi
  done
}

nb_down() {
  local ns
  for ns in "${NB_BOARD:-}" "${NB_GROUND:-}"; do
    [ -n "$ns" ] || continue
    if ip netns list 2>/dev/null | grep -qw -- "$ns"; then
      # Processes still in the namespace would keep it alive: they are the caller's to stop
      # (case.sh stops its own by pid first); what is left is killed by pid here.
      local pids
      pids=$(ip netns pids "$ns" 2>/dev/null || true)
      if [ -n "$pids" ]; then
        kill -KILL $pids 2>/dev/null || true
      fi
      ip netns del "$ns" 2>/dev/null || true
    fi
  done
}

nb_ns() { if [ "$1" = board ]; then echo "$NB_BOARD"; else echo "$NB_GROUND"; fi; }
nb_if() { if [ "$1" = board ]; then echo "$NB_IF_BOARD"; else echo "$NB_IF_GROUND"; fi; }
nb_other() { if [ "$1" = board ]; then echo ground; else echo board; fi; }
nb_addr() { if [ "$1" = board ]; then echo "$NB_ADDR_BOARD"; else echo "$NB_ADDR_GROUND"; fi; }
nb_exec() { local side=$1; shift; ip netns exec "$(nb_ns "$side")" "$@"; }

nb_loss() {  # SIDE PERCENT
  local per_mille
  per_mille=$(awk -v p="$2" 'BEGIN { printf "%d", p * 10 + 0.5 }')
  nb_exec "$(nb_other "$1")" nft add rule inet acsnet fault numgen random mod 1000 '<' "$per_mille" counter name dropped drop
}
nb_block() { nb_exec "$(nb_other "$1")" nft add rule inet acsnet fault counter name dropped drop; }
nb_clear() { nb_exec "$(nb_other "$1")" nft flush chain inet acsnet fault; }

# counter NAME of SIDE: "packets bytes".
nb_counter() {
  nb_exec "$1" nft list counter inet acsnet "$2" | awk '/packets/ { for (i = 1; i <= NF; ++i) { if ($i == "packets") p = $(i + 1); if ($i == "bytes") b = $(i + 1) } } END { print p + 0, b + 0 }'
}
# The packets SIDE sent that the fault rules dropped so far (removed rules included).
nb_dropped() { nb_counter "$(nb_other "$1")" dropped | cut -d' ' -f1; }
# All counters of SIDE's namespace in one call: "tx P B rx P B escaped P B fault_dropped P"
# (fault_dropped: arrivals at SIDE dropped, i.e. of what the other side sent).
nb_counters() {
  nb_exec "$1" nft list counters table inet acsnet | awk '
    /counter [a-z]+ \{/ { name = $2 }
    /packets/ { for (i = 1; i <= NF; ++i) { if ($i == "packets") p[name] = $(i + 1); if ($i == "bytes") b[name] = $(i + 1) } }
    END { printf "tx %d %d rx %d %d escaped %d %d fault_dropped %d\n", p["tx"], b["tx"], p["rx"], b["rx"], p["escaped"], b["escaped"], p["dropped"] }'
}

nb_rate() {  # SIDE RATE BURST LATENCY (tc tbf units, e.g. 8kbit 1600 200ms)
  nb_exec "$1" tc qdisc replace dev "$(nb_if "$1")" root tbf rate "$2" burst "$3" latency "$4"
}
nb_unrate() { nb_exec "$1" tc qdisc del dev "$(nb_if "$1")" root 2>/dev/null || true; }
# tbf's own drop count on SIDE.
nb_tbf_dropped() {
  nb_exec "$1" tc -s qdisc show dev "$(nb_if "$1")" | awk '/dropped/ { for (i = 1; i <= NF; ++i) if ($i == "(dropped") { gsub(",", "", $(i + 1)); print $(i + 1); exit } }'
}

nb_link() { ip -n "$(nb_ns "$1")" link set "$(nb_if "$1")" "$2"; }

# netem (delay, jitter) is a kernel option (CONFIG_NET_SCH_NETEM): try it on the board's veth.
NB_NETEM_MESSAGE=""
nb_netem_probe() {
  local out
  if out=$(nb_exec board tc qdisc add dev "$NB_IF_BOARD" root netem delay 1ms 2>&1); then
    nb_exec board tc qdisc del dev "$NB_IF_BOARD" root 2>/dev/null || true
    NB_NETEM_MESSAGE="netem available"
    return 0
  fi
  NB_NETEM_MESSAGE="tc qdisc add ... netem: $out"
  return 1
}
