#pragma once
// Particle snapshots for ParaView: one HDF5 file per snapshot and an XDMF 3 file
// describing it (Polyvertex topology, one vertex per particle). Open the .xdmf
// in ParaView ("Xdmf3 Reader") and render radius-scaled sphere glyphs.
//
// HDF5 layout of a snapshot (N particles, B bodies):
//   /particles/position   N x 3 f64, m        /particles/radius     N f64, m
//   /particles/kind       N i32 (ParticleKind) /particles/speed      N f64, m/s
//   /particles/elevation  N f64 (= z, m: ParaView colours by a scalar)
//   /particles/velocity   N x 3 f64, m/s (only with SnapshotOptions::velocity_vectors)
//   /bodies/position, velocity, spin  B x 3 f64 (world frame; spin in rad/s)
//   /bodies/orientation   B x 4 f64, quaternion (w, x, y, z), body -> world
//   attributes on "/": time (s), step, particles, spheres, bodies;
//   on /bodies: names, joined by ','.
//
// Body members are moved to their body's pose only while their part of the body
// is active: the caller must call dem::World::sync_all_members() before writing a
// snapshot, or inactive members are drawn where they were last synchronised.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/scene.hpp"
#include "dem/state.hpp"

namespace terra {

enum class ParticleKind : std::int32_t { free_soil = 0, frozen = 1, wheel_member = 2 };

struct SnapshotOptions {
  bool velocity_vectors = false;  // also write per-particle velocity (N x 3) for glyphs
  int deflate_level = 0;          // 1..9 compresses the particle datasets
};

// Writes one snapshot to h5_path and an XDMF file describing it to xdmf_path.
// The XDMF refers to the HDF5 file by its path relative to the XDMF's folder, so
// both can be moved together. Throws dem::io::Hdf5Error or std::runtime_error.
void write_snapshot(const std::string& h5_path, const std::string& xdmf_path,
                    const dem::Scene& scene, const dem::State& state, double time,
                    const SnapshotOptions& options = {});

// A numbered series of snapshots in one folder, <stem>_000000.h5, <stem>_000001.h5,
// ..., indexed by <stem>.xdmf, a temporal collection. The index is rewritten (to a
// temporary file, then renamed) after every snapshot, so a partial or running
// simulation can be opened at any time.
class SnapshotSeries {
 public:
  explicit SnapshotSeries(std::filesystem::path directory, std::string stem = "snapshot",
                          SnapshotOptions options = {});

  // Writes the next snapshot and rewrites the index; returns the snapshot's path.
  std::filesystem::path append(const dem::Scene& scene, const dem::State& state, double time);

  // Continues a series an earlier process wrote (a run resumed from a checkpoint):
  // takes its first times.size() snapshots, which must exist with these times, as
  // written and rewrites the index; later files are overwritten as the series goes on.
  // Throws std::runtime_error (or dem::io::Hdf5Error) for a missing or other snapshot.
  void resume(const std::vector<double>& times);

  [[nodiscard]] const std::filesystem::path& index_path() const { return index_path_; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] std::vector<double> times() const;  // of the snapshots written, in order

 private:
  std::string file_name(std::size_t number) const;  // <stem>_<number>.h5
  void write_index() const;
  struct Entry {
    std::string h5_name;  // relative to the directory
    double time;
    std::size_t particles;
  };
  std::filesystem::path directory_;
  std::string stem_;
  SnapshotOptions options_;
  std::filesystem::path index_path_;
  std::vector<Entry> entries_;
};

}  // namespace terra
