#pragma once
// dem::Checkpoint in HDF5, with the caller's own state beside it, so an interrupted
// run resumes inside itself. Values are stored exactly (f64, no conversion).
//
//   /particles/{position,velocity,spin,force,torque}  N x 3
//   /bodies/{position,velocity,spin,angular_momentum,force,torque,contact_force,
//            contact_torque,external_force,external_torque,reference_position}  B x 3
//   /bodies/{orientation,reference_orientation}  B x 4 (w x y z)   /bodies/{contacts,last_contacts} B
//   /walls/{point,velocity} W x 3, /walls/{normal_force,filtered_force} W, /walls/shear (W n) x 3
//   /lists/{spheres,members}/{particle,partner} P i32, image P u8, shear P x 3
//   /lists/reference_position n x 3, /retired R i32, /extras/<name> f64
//   attributes on /: fingerprint, format, engine_version, sphere_count, time, step,
//   list_builds, contacts, worst_overlap_ratio, worst_i, worst_j
//
// Written through wheelsoil::AtomicFile (a temporary, fsync, rename): a process killed
// mid-write leaves the previous checkpoint (or none), never half of one. The file is
// sealed (io/sealed_file.hpp) with its fingerprint: every byte, attributes included,
// is checked before a resume, so an edited or damaged checkpoint is refused, never
// resumed. Checkpoints from before seals are refused the same way (the run restarts).
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "dem/checkpoint.hpp"

namespace terra {

// A checkpoint that cannot serve: another run's fingerprint, not a checkpoint, or a
// damaged, truncated, edited or unreadable file.
class CheckpointError : public wheelsoil::IntegrityError {
 public:
  using wheelsoil::IntegrityError::IntegrityError;
};

// The caller's own state, by name (letters, digits and '_'): series so far,
// accumulators, counters (doubles hold integers exactly up to 2^53).
using CheckpointExtras = std::map<std::string, std::vector<double>>;

// `fingerprint` is the caller's identity of the run (what must match to resume).
// Throws dem::io::Hdf5Error or std::filesystem::filesystem_error on file errors,
// std::invalid_argument on a bad extras name.
void write_checkpoint(const std::filesystem::path& path, const dem::Checkpoint& checkpoint,
                      const std::string& fingerprint, const CheckpointExtras& extras = {});

struct LoadedCheckpoint {
  dem::Checkpoint world;
  CheckpointExtras extras;
};
// Throws CheckpointError naming the file: both fingerprints when the file's is not
// `fingerprint`; what is wrong when it is missing, unsealed, damaged, unreadable or
// not a checkpoint (inconsistent sizes). Whether it fits a scene is
// dem::World::load_checkpoint's check.
LoadedCheckpoint read_checkpoint(const std::filesystem::path& path, const std::string& fingerprint);

}  // namespace terra
