// GoogleTest main for tests that run on several MPI ranks (tests/mpi, and
// tests/gpu, whose Simulation needs MPI at 1 rank too): MPI is started once,
// only rank 0 prints, and the exit code is the same on every rank (a
// failure on any rank fails the test everywhere, never a hang).
#include <gtest/gtest.h>

#include "icedem/comm/communicator.hpp"

int main(int argc, char** argv) {
  icedem::MpiSession mpi(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  const icedem::Communicator comm = icedem::Communicator::world();
  if (!comm.isRoot()) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int local = RUN_ALL_TESTS();
  const bool failed = comm.anyAll(local != 0);
  return failed ? 1 : 0;
}
