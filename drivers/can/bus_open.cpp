#include "drivers/can/bus_open.hpp"
#include "error/error.hpp"

#include <array>
#include <stdexcept>

#include "drivers/can/socket_can_bus.hpp"
#include "drivers/motor/canopen.hpp"

namespace tandem::drivers {

std::vector<CanFilter> controller_filters(const BusLayout& layout, const BusConfig& bus) {
  std::vector<CanFilter> f;
  auto exact = [&f](std::uint32_t id) { f.push_back({id, id > 0x7FF ? 0x1FFFFFFFU : 0x7FFU}); };
  for (const std::string& name : bus.nodes) {
    const NodeConfig* n = layout.node(name);
    if (n == nullptr) continue;
    if (n->kind == NodeKind::kQdd) {
      std::array<QddRxId, 4> ids{};
      const std::size_t k = qdd_rx_ids(n->qdd, ids);
      for (std::size_t i = 0; i < k; ++i) f.push_back({ids[i].id, ids[i].extended ? 0x1FFFFFFFU : 0x7FFU});
      continue;
    }
    if (n->kind == NodeKind::kFtSensor) {
      exact(n->ft.cob_id_a);
      exact(n->ft.cob_id_b);
      continue;
    }
    for (std::uint8_t i = 0; i < n->pdo.tpdo_count; ++i) exact(n->pdo.tpdo[i].cob_id);
    exact(kEmcyBase + n->node_id);
    exact(kHeartbeatBase + n->node_id);
    exact(kSdoTxBase + n->node_id);
  }
  return f;
}

OpenedBus open_controller_bus(const BusLayout& layout, const BusConfig& bus, const std::string& node_name) {
  const std::vector<CanFilter> filters = controller_filters(layout, bus);
  OpenedBus o;
  if (bus.interface.rfind("sim:", 0) == 0) {
    o.sim = SimBus::open(bus.interface.substr(4));
    // A SimBus node holds at most kMaxFilters; beyond that it receives everything.
    const bool fits = filters.size() <= SimBus::kMaxFilters;
    o.port = o.sim->attach(node_name,
                           fits ? std::span<const CanFilter>(filters) : std::span<const CanFilter>(), true);
    return o;
  }
  if (bus.interface.empty()) throw IoError("bus " + bus.name + ": no interface");
  SocketCanConfig c;
  c.interface = bus.interface;
  c.filters = filters;
  c.receive_errors = true;
  auto s = std::make_unique<SocketCanBus>(c);
  s->configure();
  o.port = std::move(s);
  return o;
}

}  // namespace tandem::drivers
