#pragma once
// Where a command's output may go (export --out FILE, plot --out DIR). The rule, the
// same for both: missing folders on the way are created (as mkdir -p would), and an
// output is refused (wheelsoil::BadInputError, before anything is written) when it is
// one of the command's inputs (the database, its -wal/-shm, the study file), when a
// file stands where a folder must be, or the other way round. Outputs are written
// whole or not at all (wheelsoil::AtomicFile), so a command never exits 0 having
// written nothing.
#include <filesystem>
#include <vector>

namespace campaign {

enum class OutputKind { kFile, kFolder };

// Creates the missing folders of `out` (for kFolder, `out` itself) after the checks.
void prepare_output(const std::filesystem::path& out, OutputKind kind,
                    const std::vector<std::filesystem::path>& inputs);

}  // namespace campaign
