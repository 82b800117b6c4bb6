#pragma once
// LCM channel names and the default URL (DESIGN.md "LCM channels").
#include <string>
#include <string_view>

namespace tandem::side {

/// Loopback multicast, nothing leaves the host (ttl=0); tests and the demo.
inline constexpr std::string_view kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

/// "TANDEM_<VEHICLE>_<SUFFIX>" with the vehicle name upper-cased, e.g.
/// channel("romeo", "STATE") == "TANDEM_ROMEO_STATE".
[[nodiscard]] std::string channel(std::string_view vehicle, std::string_view suffix);

/// Where tandem-gains keygen puts a vehicle's key and where tandem-gains and
/// tandem-side look for it without --key / --gains-key:
/// $HOME/.config/tandem/keys/<vehicle>.key.
[[nodiscard]] std::string default_gains_key_path(std::string_view vehicle);

}  // namespace tandem::side
