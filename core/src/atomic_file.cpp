#include "rotafold/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "rotafold/error.h"

namespace rotafold {

namespace {

constexpr std::size_t kChunkBytes = 64u << 10;

std::string systemMessage(int error) {
    return std::strerror(error);
}

// Owns the temporary until it has been renamed into place.
class TemporaryFile {
public:
    explicit TemporaryFile(std::string path) : m_path(std::move(path)) {}
    TemporaryFile(const TemporaryFile&) = delete;
    TemporaryFile& operator=(const TemporaryFile&) = delete;
    ~TemporaryFile() {
        if (m_descriptor >= 0) {
            ::close(m_descriptor);
        }
        if (!m_committed && !m_path.empty()) {
            ::unlink(m_path.c_str());
        }
    }
    std::string& path() { return m_path; }
    int& descriptor() { return m_descriptor; }
    void commit() { m_committed = true; }

private:
    std::string m_path;
    int m_descriptor = -1;
    bool m_committed = false;
};

}  // namespace

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes,
                         const WriteFaultInjector& fault) {
    const std::string target = path.string();
    // The injected fault is checked before the system call, which then does not happen.
    auto failed = [&](WriteStep step, int chunk, const auto& systemCallFails) {
        if (fault && fault(step, chunk)) {
            errno = EIO;
            return true;
        }
        return static_cast<bool>(systemCallFails());
    };
    auto unchanged = [&](const std::string& what, int error) {
        return Error("cannot save '" + target + "': " + what + " (" + systemMessage(error) +
                     "); the file on disk is unchanged");
    };

    const std::filesystem::path folder =
        path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    // mkstemp: a unique name, so two saves (or an autosave and a save) never share a temporary.
    TemporaryFile temporary((folder / ("." + path.filename().string() + ".XXXXXX")).string());
    if (failed(WriteStep::CreateTemporary, 0,
               [&] { return (temporary.descriptor() = ::mkstemp(temporary.path().data())) < 0; })) {
        const int error = errno;
        if (temporary.descriptor() < 0) {
            temporary.path().clear();  // nothing was created
        }
        throw unchanged("the folder does not exist or is not writable", error);
    }
    // mkstemp creates 0600; keep the target's permissions, or the usual 0644 for a new file.
    struct stat existing {};
    const mode_t mode = ::stat(target.c_str(), &existing) == 0 ? (existing.st_mode & 07777)
                                                               : static_cast<mode_t>(0644);
    ::fchmod(temporary.descriptor(), mode);

    std::size_t written = 0;
    for (int chunk = 0; written < bytes.size(); ++chunk) {
        const std::size_t count = std::min(kChunkBytes, bytes.size() - written);
        ssize_t result = -1;
        failed(WriteStep::WriteChunk, chunk, [&] {
            result = ::write(temporary.descriptor(), bytes.data() + written, count);
            return result < 0;
        });
        if (result < 0) {
            if (errno == EINTR) {
                --chunk;
                continue;
            }
            throw unchanged("writing failed (is the disk full?)", errno);
        }
        written += static_cast<std::size_t>(result);
    }
    if (failed(WriteStep::Sync, 0, [&] { return ::fsync(temporary.descriptor()) != 0; })) {
        throw unchanged("flushing to the disk failed", errno);
    }
    const int descriptor = std::exchange(temporary.descriptor(), -1);
    bool closed = false;
    if (failed(WriteStep::Close, 0, [&] {
            closed = true;  // Linux releases the descriptor even when close fails
            return ::close(descriptor) != 0;
        })) {
        const int error = errno;
        if (!closed) {
            ::close(descriptor);
        }
        throw unchanged("closing the file failed", error);
    }
    if (failed(WriteStep::Rename, 0,
               [&] { return ::rename(temporary.path().c_str(), target.c_str()) != 0; })) {
        throw unchanged("replacing the old file failed", errno);
    }
    temporary.commit();
    const int folderDescriptor = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    const bool folderSynced = folderDescriptor >= 0 && ::fsync(folderDescriptor) == 0;
    const int folderError = errno;
    if (folderDescriptor >= 0) {
        ::close(folderDescriptor);
    }
    if (failed(WriteStep::SyncFolder, 0, [&] { return !folderSynced; })) {
        throw Error("saved '" + target + "', but flushing its folder failed (" +
                    systemMessage(folderSynced ? errno : folderError) +
                    "); after a power cut the old file may come back");
    }
}

}  // namespace rotafold
