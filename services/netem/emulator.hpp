#pragma once
// dg-netem's two ways of emulating the link on one device, both until a stop is requested
// (SIGINT/SIGTERM), both undoing what they installed before they return.
#include <string>

#include "netem/link.hpp"

namespace dg::netem {

// The kernel's netem qdisc: `tc qdisc add dev DEV root netem …`. False (and nothing installed) when
// the kernel has no netem; then the caller falls back to nfqueue(). With tc, netem's own rules apply:
// its jitter may reorder packets.
bool tc_available(const std::string& dev, const LinkProfile& p);
int run_tc(const std::string& dev);

// Userspace: an iptables rule sends every IPv4 packet leaving through DEV (OUTPUT, so this host's own
// traffic in this host's direction) to NFQUEUE `queue`; each is held until `link` releases it, or
// dropped. At the stop the rule goes first, then every packet still held or queued is accepted.
// `--queue-bypass`: while no emulator listens, packets pass unemulated instead of being dropped.
int run_nfqueue(const std::string& dev, int queue, Link link);

}  // namespace dg::netem
