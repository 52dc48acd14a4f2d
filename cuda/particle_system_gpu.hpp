#pragma once
/// \file particle_system_gpu.hpp
/// The CUDA backend: particle, bond and contact state live on the GPU for the
/// whole run (device mirrors of every ParticleStore array, with headroom);
/// the hot methods launch the same ICEDEM_HD bodies as the CPU backend
/// through forEachDevice. Plain C++ header (no CUDA types): the device side is
/// behind a pointer to an implementation in particle_system_gpu.cu.
///
/// Where the state is: after construction the host store is authoritative
/// (the lattice is generated, or a checkpoint read, there). The first call
/// that needs the device uploads it (syncToDevice); from then on the device
/// is authoritative for the rest of the run. Rebuilds stay on the device:
/// the Simulation reads the owned x (ownedX) to decide migration and ghosts,
/// and only the migrants' records (packParticles / replaceOwned) and the
/// ghost records cross to the host. syncToHost copies the whole state into
/// the host store for checkpoints and snapshots without giving up the
/// device's authority; syncToDevice uploads the host store (after the host
/// was written). Slot arrays (bonds, contacts, neighbours) are slot-major
/// on the device (ParticleView::slot_stride) and particle-major on the host;
/// the whole-state copies transpose them.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "icedem/particle_system.hpp"

namespace icedem {

class ParticleSystemGPU : public ParticleSystem {
 public:
  /// \param device  CUDA device ordinal (cudaSetDevice)
  ParticleSystemGPU(int64_t global_count, int device);
  ~ParticleSystemGPU() override;
  ParticleSystemGPU(const ParticleSystemGPU&) = delete;
  ParticleSystemGPU& operator=(const ParticleSystemGPU&) = delete;

  void syncToHost() override;
  void syncToDevice() override;

  int nOwned() override;
  int nTotal() override;
  const int32_t* neighborCounts() override;
  const double* ownedX() override;
  void packParticles(const std::vector<int32_t>& idx, std::vector<double>& out) override;
  void replaceOwned(const std::vector<int32_t>& keep, const std::vector<double>& arrivals) override;
  void resizeGhosts(int n_ghosts) override;
  void clearMarks(const ClearRule& r, std::vector<int32_t>& marks) override;
  void applyFeedEdit(const FeedEditLists& e) override;
  void growGidSpace(int64_t n) override;

  void kickDrift(const StepParams& s, double speed_mid) override;
  using ParticleSystem::computeForces;
  void computeForces(const StepParams& s, ForcePart part) override;
  std::vector<int32_t> forcePartList(ForcePart part) override;
  void kick(const StepParams& s) override;
  double maxDisplacementSq() override;
  double maxSpeedSq() override;
  RebuildCheck rebuildCheck(double half_skin) override;
  StepCounts counts() override;
  void tallyCounts() override;
  StepCounts takeCounts() override;
  std::vector<PileContribution> pileContributions() override;
  const PileState* pileState() override;
  void setPileState(const PileState& s) override;
  PileState readPileState() override;
  void advancePile(double dt_finish, double dt_begin) override;
  int64_t buildNeighbors(const NeighborBuild& nb) override;
  void packGhosts(const std::vector<int32_t>& idx, std::vector<double>& out) override;
  void unpackGhosts(int first, const std::vector<double>& in) override;
  bool hasDeviceState() const override { return true; }
  bool deviceMemoryIsHostMemory() const override;
  void setGhostRefreshOnDevice(bool on) override;
  const double* packGhostRefresh(int side, const std::vector<int32_t>& idx) override;
  double* ghostRefreshBuffer(int side, int n) override;
  void unpackGhostRefresh(int side, int first, int n) override;

  /// True once the device holds the authoritative state (after the upload).
  bool deviceCurrent() const;
  /// Wall seconds of the last whole-state copy each way [s] and bytes moved.
  double lastSyncToHostSeconds() const;
  double lastSyncToDeviceSeconds() const;
  double lastSyncBytes() const;
  /// Whole-state copies so far, each way (the upload at the first step
  /// counts one; rebuilds add none).
  long long copiesToHost() const;
  long long copiesToDevice() const;
  /// "exact (--fmad=false)" or "fma (--fmad=true)": the physics kernels in use.
  const char* arithmetic() const;
  /// Device ordinal and name.
  int device() const;
  const char* deviceName() const;
  /// The force kernel's launch: its name ("lb4", ...) and how it was decided
  /// (the line printed at the first force evaluation; "" before it).
  std::string forceLaunch() const;
  const std::string& forceLaunchDecision() const;
  /// Forgets the decision: the next force evaluation decides again, on the
  /// state of then (tests: the tuner must leave a moving state untouched).
  void retuneForces();

  struct Device;  ///< the device side (opaque outside particle_system_gpu.cu)

 private:
  /// The maximum of n doubles in device memory (CUB), to the host.
  double maxOf(const double* in, int n);
  /// The max of in[0..n) into reduce_out[slot], queued (no wait).
  void maxOfAsync(const double* in, int n, int slot);
  void ensureDevice();  ///< uploads the host state if nothing is on the device yet
  std::unique_ptr<Device> m_d;
};

}  // namespace icedem
