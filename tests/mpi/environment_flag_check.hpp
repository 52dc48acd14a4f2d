#pragma once
/// \file environment_flag_check.hpp
/// The check every 0/1 environment switch of a Simulation gets: a switch
/// chooses between two paths of the same bits, so a value other than 0 or 1
/// must not silently pick one (launch_tuning::environmentFlag).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/simulation.hpp"

namespace icedem {

/// Constructing a Simulation of the tiny case with `name`=`bad` throws a
/// ConfigError naming the variable and the choices; with `name`=0 it does
/// not. The variable is unset afterwards.
inline void expectBadSwitchValueIsAnError(const char* name, const char* bad) {
  const Communicator comm = Communicator::world();
  const Config c = loadConfig(ICEDEM_SOURCE_DIR "/tests/cases/tiny.toml");
  RunOptions ro;
  ro.write_history = false;
  ro.progress = false;
  ASSERT_EQ(setenv(name, bad, 1), 0);
  try {
    Simulation sim(c, comm, ro);
    ADD_FAILURE() << name << "=" << bad << " was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0 or 1"), std::string::npos) << e.what();
  }
  ASSERT_EQ(setenv(name, "0", 1), 0);
  EXPECT_NO_THROW(Simulation(c, comm, ro));
  unsetenv(name);
}

}  // namespace icedem
