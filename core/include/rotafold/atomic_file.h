#pragma once
// Writing a file so that a crash, a full disk or a failed write never leaves it half-written:
// the bytes go to a temporary file in the same folder, are flushed to the disk, and the temporary
// replaces the target by rename(2), which POSIX makes atomic.

#include <filesystem>
#include <functional>
#include <string_view>

namespace rotafold {

// The steps of an atomic write, in the order they happen.
enum class WriteStep {
    CreateTemporary,  // create the temporary next to the target
    WriteChunk,       // one write(2) of at most 64 KiB (repeats)
    Sync,             // fsync(2) of the temporary
    Close,            // close(2) of the temporary
    Rename,           // rename(2) over the target: the commit point
    SyncFolder,       // fsync(2) of the folder, so that the rename itself survives a power cut
};

// For tests: called before each step; returning true makes that step fail as if the system
// call had failed (the write is then rolled back exactly as for a real failure).
using WriteFaultInjector = std::function<bool(WriteStep step, int chunk)>;

// Throws Error with a message naming the file and the cause; on failure the target is unchanged
// and the temporary removed. A failure after the rename (SyncFolder) is reported but the new
// file is in place. The target keeps its permissions when it exists.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         const WriteFaultInjector& fault = {});

// Text files are bytes.
inline void writeTextFileAtomically(const std::filesystem::path& path, std::string_view text) {
    writeFileAtomically(path, text);
}

}  // namespace rotafold
