// Helpers shared by the electrics tests.
#pragma once

#include <random>
#include <string>
#include <string_view>

#include "electrics/network.hpp"

namespace bearingsim::electrics::testing {

// stem + number. (Spelt out because GCC 12 warns falsely, -Wrestrict, on
// "literal" + std::to_string(k).)
inline std::string numbered(std::string_view stem, int number) {
  std::string name(stem);
  name += std::to_string(number);
  return name;
}

// A connected random network: `nodes` nodes besides ground, a random spanning tree plus
// `extra` chords of resistors (log-uniform 0.1 .. 10 ohm), a DC/AC voltage source and two
// current sources; with `capacitors`, a capacitor (log-uniform 1 nF .. 1 uF) on some branches.
inline Network random_network(unsigned seed, int nodes, int extra, bool capacitors) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> decades(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Network net;
  for (int k = 1; k <= nodes; ++k) net.add_node(numbered("n", k));
  int element = 0;
  auto add_branch = [&](NodeId a, NodeId b) {
    net.add_resistor(numbered("R", element++), a, b, std::pow(10.0, decades(random)));
    if (capacitors && unit(random) < 0.5)
      net.add_capacitor(numbered("C", element++), a, b,
                        std::pow(10.0, 3.0 * decades(random) - 6.0));
  };
  for (int k = 1; k <= nodes; ++k)
    add_branch(static_cast<NodeId>(k), std::uniform_int_distribution<int>(0, k - 1)(random));
  for (int k = 0; k < extra; ++k) {
    const int a = std::uniform_int_distribution<int>(0, nodes)(random);
    int b = std::uniform_int_distribution<int>(0, nodes - 1)(random);
    if (b >= a) ++b;
    add_branch(static_cast<NodeId>(a), static_cast<NodeId>(b));
  }
  net.add_voltage_source("Vdrive", net.node("n1"), kGround, 2.5, 1.0, 20.0);
  net.add_current_source("Ia", net.node("n3"), net.node("n7"), 0.7, 0.3, -45.0);
  net.add_current_source("Ib", kGround, net.node(numbered("n", nodes)), 1.2, 0.5, 90.0);
  return net;
}

}  // namespace bearingsim::electrics::testing
