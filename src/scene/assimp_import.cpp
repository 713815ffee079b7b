#include <keyray/scene/assimp_import.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/paths.hpp>
#include <keyray/core/signals.hpp>
#include <keyray/core/text.hpp>
#include <keyray/scene/deform.hpp>

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/matrix_decompose.hpp>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <fstream>
#include <iterator>
#include <sstream>
#include <functional>
#include <map>
#include <new>
#include <optional>
#include <vector>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw Error(ErrorKind::Data, path + ": " + what); }

/// Assimp's own message, short: its first line, escaped and cut
std::string assimpMessage(const std::string& message) {
    const std::string line = message.substr(0, message.find('\n'));
    return line.empty() ? "no reason given" : excerpt(line, 120);
}

/// Every file Assimp opens besides the model itself (a Collada's external parts, an OBJ's .mtl read
/// by some importers, ...) is resolved by resolveModelReference: inside the model's folder tree. The
/// first refusal is kept and thrown after the read (Assimp's callbacks must not throw).
class ContainedIOSystem : public Assimp::DefaultIOSystem {
public:
    explicit ContainedIOSystem(std::string model) : model_(std::move(model)) {}

    bool Exists(const char* file) const override {
        const std::optional<std::string> resolved = resolve(file);
        return resolved && DefaultIOSystem::Exists(resolved->c_str());
    }
    Assimp::IOStream* Open(const char* file, const char* mode) override {
        if (std::string(mode).find_first_of("wa+") != std::string::npos) return nullptr;  // keyray writes no model files
        const std::optional<std::string> resolved = resolve(file);
        return resolved ? DefaultIOSystem::Open(resolved->c_str(), mode) : nullptr;
    }

    mutable std::optional<Error> error;

private:
    std::optional<std::string> resolve(const char* file) const {
        const std::string name(file ? file : "");
        if (name == model_) return name;
        const std::string folder = fs::path(model_).parent_path().string();
        const std::string reference = !folder.empty() && name.rfind(folder + "/", 0) == 0 ? name.substr(folder.size() + 1) : name;
        try {
            return resolveModelReference(model_, reference, "file");
        } catch (const Error& e) {
            if (!error) error = e;
            return std::nullopt;
        }
    }
    std::string model_;
};

/// An element of a PLY header: its name, count and property types (scalars: it has no list property)
struct PlyElement {
    std::string name;
    std::size_t count = 0;
    std::vector<std::string> types;
    bool scalars = true;
};

/// A binary PLY's vertices, when they are its first element and of scalar properties: a NaN or infinite
/// coordinate made Assimp drop the triangles and say only "No meshes remaining"
void checkBinaryFinite(const std::string& path, const std::string& text, std::size_t start, const PlyElement& vertex) {
    if (vertex.name != "vertex" || !vertex.scalars || start == 0) return;
    const bool big = text.find("format binary_big_endian") < start;
    static const std::map<std::string, std::size_t> kSizes = {{"char", 1},  {"uchar", 1},  {"int8", 1},   {"uint8", 1},   {"short", 2},
                                                             {"ushort", 2}, {"int16", 2},  {"uint16", 2}, {"int", 4},     {"uint", 4},
                                                             {"int32", 4},  {"uint32", 4}, {"float", 4},  {"float32", 4}, {"double", 8},
                                                             {"float64", 8}};
    std::vector<std::size_t> sizes;
    std::vector<bool> reals;
    for (const std::string& type : vertex.types) {
        sizes.push_back(kSizes.at(type));
        reals.push_back(type.find("float") == 0 || type == "double");
    }
    const std::uint16_t one = 1;
    const bool swap = big != (*reinterpret_cast<const unsigned char*>(&one) == 0);  // the file's byte order is not this machine's
    std::size_t at = start;
    for (std::size_t v = 0; v < vertex.count; ++v)
        for (std::size_t p = 0; p < sizes.size(); ++p) {
            const std::size_t size = sizes[p];
            if (at + size > text.size()) return;  // cut short: Assimp's own check
            if (reals[p]) {
                unsigned char bytes[8];
                for (std::size_t b = 0; b < size; ++b) bytes[b] = static_cast<unsigned char>(text[at + (swap ? size - 1 - b : b)]);
                double value = 0;
                if (size == 4) {
                    float f = 0;
                    std::memcpy(&f, bytes, 4);
                    value = f;
                } else {
                    std::memcpy(&value, bytes, 8);
                }
                if (!std::isfinite(value))
                    fail(path, "vertex " + std::to_string(v) + ", property " + std::to_string(p) + ": expected a finite number, got " + formatNumber(value));
            }
            at += size;
        }
}

/// Assimp reads what it can of a cut ASCII PLY or STL and says nothing: the file's own structure is
/// checked first (an ASCII STL ends with `endsolid`; an ASCII PLY has a line for each element its
/// header declares).
void checkComplete(const std::string& path, const std::string& text) {
    const std::string ext = lowerExtension(path);
    if (ext != ".stl" && ext != ".ply") return;
    if (ext == ".stl") {
        // ASCII when it starts with "solid" and has no NUL in its first 84 bytes (binary STL headers may start with "solid")
        const bool ascii = text.rfind("solid", 0) == 0 && text.find('\0') >= std::min<std::size_t>(84, text.size());
        if (ascii && text.find("endsolid") == std::string::npos) fail(path, "an ASCII STL file without 'endsolid': cut short?");
        return;
    }
    const std::size_t header = text.find("end_header");
    if (text.rfind("ply", 0) != 0) return;  // Assimp's own checks
    if (header == std::string::npos) fail(path, "a PLY file without 'end_header'");
    if (header + 10 < text.size() && text[header + 10] != '\n' && text[header + 10] != '\r')
        fail(path, "a PLY file whose 'end_header' is not a line of its own");
    // Every header line is one the format knows: a malformed one made Assimp 5.2 loop for ever (fuzz_assimp)
    std::istringstream lines(text.substr(0, header));
    std::vector<PlyElement> elements;
    std::size_t declared = 0;
    long number = 0;
    for (std::string line; std::getline(lines, line);) {
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        double count = 0;
        std::vector<std::string> rest;
        for (std::string w; words >> w;) rest.push_back(w);
        // property TYPE NAME, or property list COUNT_TYPE TYPE NAME: an extra word made Debian's Assimp abort (an ai_assert)
        // ... and of a type PLY has: an unknown one (a cut "floa") made Assimp 5.2 loop for ever (fuzz_assimp)
        static const std::set<std::string> kTypes = {"char",  "uchar",  "short", "ushort", "int",    "uint",   "float",  "double",
                                                     "int8",  "uint8",  "int16", "uint16", "int32",  "uint32", "float32", "float64"};
        const auto typed = [&](std::size_t i) { return kTypes.count(rest[i]) > 0; };
        const bool property = keyword == "property" &&
                              ((rest.size() == 2 && typed(0)) || (rest.size() == 4 && rest[0] == "list" && typed(1) && typed(2)));
        const bool element = keyword == "element" && rest.size() == 2 && std::istringstream(rest[1]) >> count && count >= 0;
        const bool known = (number == 1 && line == "ply") || keyword == "format" || keyword == "comment" || keyword == "obj_info" || property || element;
        if (!known) fail(path + ":" + std::to_string(number), "expected a PLY header line (format, element, property, comment), got " + excerpt(line));
        if (keyword == "element") declared += std::size_t(std::min(count, 1e15));
        // The first element's properties, while they are scalars (for the binary NaN check below)
        if (element) elements.push_back({rest[0], std::size_t(std::min(count, 1e15)), {}, true});
        if (property && elements.size() == 1) {
            if (rest[0] == "list") elements[0].scalars = false;
            else elements[0].types.push_back(rest[0]);
        }
    }
    if (text.find("format ascii") > header) {
        checkBinaryFinite(path, text, text.find('\n', header) + 1, elements.empty() ? PlyElement{} : elements[0]);
        return;  // Assimp checks the sizes
    }
    std::size_t present = 0;
    std::istringstream body(text.substr(text.find('\n', header) == std::string::npos ? text.size() : text.find('\n', header) + 1));
    long lineNumber = number + 1;  // end_header's
    for (std::string line; std::getline(body, line);) {
        ++lineNumber;
        if (line.find_first_not_of(" \t\r") != std::string::npos) ++present;
        // A NaN or infinite number: Assimp drops the triangles it touches and says only "No meshes remaining"
        std::istringstream words(line);
        for (std::string w; words >> w;) {
            char* end = nullptr;
            const double value = std::strtod(w.c_str(), &end);
            if (end != w.c_str() && !std::isfinite(value)) fail(path + ":" + std::to_string(lineNumber), "expected finite numbers, got " + excerpt(w));
        }
    }
    if (present < declared)
        fail(path, "its header declares " + std::to_string(declared) + " elements, but only " + std::to_string(present) + " lines follow it: cut short?");
}

}  // namespace
}  // namespace keyray::scene

// Debian's Assimp is built with its internal checks on (ASSIMP_BUILD_DEBUG): a failed one called
// aiAssertViolation, which aborted the process (a PLY whose face lines leave out the vertex count
// aborted in TriangulateProcess, exit 134). The library calls it through its PLT, so this definition in
// keyray takes its place: the check becomes an exception, which ReadFile's caller below turns into the
// file's "cannot be read" error (exit 65).
namespace Assimp {
void aiAssertViolation(const char* failedExpression, const char* file, int line);
void aiAssertViolation(const char* failedExpression, const char* file, int line) {
    throw std::runtime_error(std::string("an internal check failed (") + failedExpression + ", " +
                             std::filesystem::path(file).filename().string() + ":" + std::to_string(line) + ")");
}
}  // namespace Assimp

namespace keyray::scene {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define KEYRAY_IMPORT_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define KEYRAY_IMPORT_SANITIZED 1
#endif
#endif

#ifdef KEYRAY_IMPORT_SANITIZED
extern "C" void __sanitizer_set_death_callback(void (*callback)());
#endif

namespace {

ImporterLimits importerLimits;

/// The address space the importer's child may add to the parent's: --max-memory when given, else the
/// machine's physical memory
double importerMemoryAllowance() {
    if (importerLimits.memoryBytes > 0) return importerLimits.memoryBytes;
    return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
}

/// This process's address space now, in bytes (the first field of /proc/self/statm, in pages); 0 if unknown
double addressSpaceNow() {
    std::ifstream statm("/proc/self/statm");
    double pages = 0;
    return statm >> pages ? pages * double(sysconf(_SC_PAGE_SIZE)) : 0;
}

std::string signalName(int signal) {
    switch (signal) {
        case SIGSEGV: return "SIGSEGV";
        case SIGBUS: return "SIGBUS";
        case SIGABRT: return "SIGABRT";
        case SIGFPE: return "SIGFPE";
        case SIGILL: return "SIGILL";
        case SIGKILL: return "SIGKILL";
        case SIGXCPU: return "SIGXCPU";
        case SIGTRAP: return "SIGTRAP";
        case SIGSYS: return "SIGSYS";
        default: return "signal " + std::to_string(signal);
    }
}

/// How a child's exit status is told: its _exit codes besides 0
constexpr int kChildOutOfMemory = 3, kChildFailed = 4;

/// Runs \p parse (Assimp reading the model, nothing else) in a forked child first, so that a file
/// that crashes Assimp 5.2 (a SIGSEGV in its Collada reader, a SIGBUS in its PLY reader: tests/bad/assimp/crash-*)
/// or makes it run for ever kills only the child; the parent then imports the same bytes, which
/// the child parsed to the end (Assimp is deterministic). Throws the file's "cannot be read" error
/// when the child died by a signal, ran past its limits or exited otherwise than with 0.
///
/// fork() without exec in a process that may already run threads (TBB's workers, Embree's, a turntable
/// or video that loads after rendering began): the child has only the thread that forked, and a lock
/// another thread held at that moment stays held for ever in the child. So the child does only what
/// does not take such locks: system calls (close_range, open, dup2, setrlimit, prctl, sigaction,
/// _exit, all async-signal-safe), and Assimp's ReadFile, which allocates with malloc (glibc's fork takes and
/// releases malloc's arena locks around the fork, so malloc works in the child), reads the file
/// already in memory and the files it refers to (through keyray's own IOSystem: open and read), and
/// uses no threads, TBB, Embree, OpenImageIO or a logger of its own (keyray installs none). The child
/// never returns into keyray's code: every exception is caught and it ends with _exit, which runs
/// no atexit handlers, static destructors or stdio flushes (the parent's buffered output is not
/// written twice). Its stdout and stderr are /dev/null; it dies with the parent (PR_SET_PDEATHSIG).
template <typename Parse>
void parseInChild(const std::string& path, const Parse& parse) {
    // Prepared before the fork: nothing in the child formats numbers or reads files of its own
    const double allowance = importerMemoryAllowance();
    [[maybe_unused]] const double before = addressSpaceNow();  // not under the sanitizers
    const rlim_t cpu = rlim_t(std::max(1.0, std::ceil(importerLimits.cpuSeconds)));
    const pid_t parent = getpid();
    const KeepChildStatus keep;  // the child's status must reach waitpid
    const pid_t pid = fork();
    if (pid < 0) throw Error(ErrorKind::Internal, path + ": cannot start the importer's process: " + std::strerror(errno));
    if (pid == 0) {
        // The child: the crash signals get their default action (no handler of keyray's, the
        // sanitizers' or libFuzzer's runs: a crash here is the importer's, not a finding), SIGINT and
        // SIGTERM too (the parent stops the child itself)
        for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGTRAP, SIGSYS, SIGXCPU, SIGINT, SIGTERM, SIGUSR1}) {
            struct sigaction action {};
            action.sa_handler = SIG_DFL;
            sigemptyset(&action.sa_mask);
            sigaction(sig, &action, nullptr);
        }
#ifdef KEYRAY_IMPORT_SANITIZED
        // A sanitizer's report in the child (an interceptor's) ends it with exit 1, not with
        // libFuzzer's death callback, which would save the input as a finding of keyray's
        __sanitizer_set_death_callback(nullptr);
#endif
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(kChildFailed);  // the parent died before prctl
        // No descriptor of the parent's but 0-2 (an ffmpeg pipe, a frame being written, a lock), and
        // stdout and stderr to /dev/null
        close_range(3, ~0U, 0);
        const int null = open("/dev/null", O_RDWR | O_CLOEXEC);
        if (null >= 0) {
            dup2(null, STDOUT_FILENO);
            dup2(null, STDERR_FILENO);
            close(null);
        }
        const struct rlimit noCore {0, 0};
        setrlimit(RLIMIT_CORE, &noCore);
        const struct rlimit cpuLimit {cpu, cpu + 1};  // SIGXCPU at the limit, SIGKILL a second later
        setrlimit(RLIMIT_CPU, &cpuLimit);
#ifndef KEYRAY_IMPORT_SANITIZED
        // Not under the sanitizers: their shadow memory reserves terabytes of address space
        if (before > 0) {
            const auto bytes = rlim_t(std::min(before + allowance, 1e18));
            const struct rlimit asLimit {bytes, bytes};
            setrlimit(RLIMIT_AS, &asLimit);
        }
#endif
        // Out of memory ends the child at once: Assimp catches std::bad_alloc itself (and would answer
        // "cannot be read" with no limit left for the parent's import)
        std::set_new_handler([] { _exit(kChildOutOfMemory); });
        try {
            parse();
        } catch (const std::bad_alloc&) {
            _exit(kChildOutOfMemory);
        } catch (...) {
            // Assimp refused the file (or an ai_assert failed): the parent gets the same answer, with its message
        }
        _exit(0);
    }
    // The parent waits, polling so that a SIGINT or SIGTERM (recorded by keyray's handler, which
    // restarts interrupted calls) stops the child at once: killed and reaped, never left behind
    // ... and, should the child wait for ever on something its CPU limit does not count (a lock that
    // was held by another thread when it was forked), gives up after ten times that limit of real time
    int status = 0;
    auto pause = std::chrono::microseconds(50);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10 * cpu);
    for (;;) {
        const pid_t done = waitpid(pid, &status, WNOHANG);
        if (done == pid) break;
        if (done < 0 && errno != EINTR) throw Error(ErrorKind::Internal, path + ": waiting for the importer's process: " + std::strerror(errno));
        const auto stop = [&] {
            kill(pid, SIGKILL);
            while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
        };
        if (std::chrono::steady_clock::now() > deadline) {
            stop();
            fail(path, "cannot be read: the importer did not finish within " + std::to_string(10 * cpu) + " s on this file");
        }
        if (const int signal = stopSignal(); signal != 0) {
            stop();
            throw Error(ErrorKind::Data, path + ": not read: stopped by " + (signal == SIGINT ? "SIGINT" : "SIGTERM"));
        }
        std::this_thread::sleep_for(pause);
        pause = std::min(pause * 2, std::chrono::microseconds(20000));
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
    std::ostringstream what;
    if (WIFSIGNALED(status) && (WTERMSIG(status) == SIGXCPU || WTERMSIG(status) == SIGKILL))
        what << "the importer ran for more than " << cpu << " s of CPU time on this file";
    else if (WIFSIGNALED(status)) what << "the importer crashed (" << signalName(WTERMSIG(status)) << ") on this file";
    else if (WEXITSTATUS(status) == kChildOutOfMemory)
        what << "the importer needed more than "
             << (allowance < 1024.0 * 1024.0 * 1024.0 ? formatNumber(std::round(allowance / (1024.0 * 1024.0))) + " MiB"
                                                        : formatNumber(std::round(allowance / (1024.0 * 1024.0 * 102.4)) / 10) + " GiB")
             << " of memory for this file"
             << (importerLimits.memoryBytes > 0 ? " (--max-memory)" : " (the machine's memory)");
    else what << "the importer failed on this file (exit " << WEXITSTATUS(status) << ")";
    fail(path, "cannot be read: " + what.str());
}

/// Formats whose Assimp readers open files named after the model's own name (MD3's skins, MD5's
/// .md5anim, Half-Life MDL's texture and sequence files, Unreal's _d.3d and _a.3d) or list other
/// model files (Irrlicht and LightWave scenes, Ogre's skeletons and materials): read by path, not
/// from the bytes in memory (docs/SECURITY.md: the file may change between the child's read and the
/// parent's)
bool readByPath(const std::string& path) {
    static const std::set<std::string> kByPath = {".md3", ".md5mesh", ".md5anim", ".md5camera", ".mdl", ".3d", ".uc",
                                                  ".irr", ".lws", ".mesh", ".xml"};
    return kByPath.count(lowerExtension(path)) > 0;
}

/// The whole file, read once: the pre-checks, the child and the parent's import all see these bytes
std::string fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw Error(ErrorKind::Io, path + ": cannot be read: " + std::strerror(errno));
    return bytes;
}

}  // namespace

void setImporterLimits(const ImporterLimits& limits) { importerLimits = limits; }

const ImporterLimits& currentImporterLimits() { return importerLimits; }

namespace {

/// The file read by Assimp, triangulated, with points and lines dropped, identical vertices joined, UVs
/// flipped to glTF's convention and the result validated; normals generated where the file has none
/// (flat, or smooth up to \p smoothing's angle).
class Reader {
public:
    Reader(const std::string& path, const shapes::Smoothing& smoothing) : path_(path) {
        requireReadableFile(path);
        bytes_ = fileBytes(path);
        if (bytes_.empty()) fail(path, "is empty (0 bytes)");
        checkComplete(path, bytes_);
        auto* io = new ContainedIOSystem(path);  // owned by the importer
        importer_.SetIOHandler(io);
        importer_.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
        importer_.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);  // no $AssimpFbx$ helper nodes
        importer_.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);                 // degenerate triangles dropped
        unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_JoinIdenticalVertices | aiProcess_FlipUVs |
                         aiProcess_FindDegenerates | aiProcess_FindInvalidData | aiProcess_ValidateDataStructure;
        if (smoothing.on) {
            importer_.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, float(std::min(smoothing.angle, 179.9)));
            flags |= aiProcess_GenSmoothNormals;
        } else {
            flags |= aiProcess_GenNormals;
        }
        // The same importer, flags and bytes in the child (a copy made by fork) and here
        const std::string hint = lowerExtension(path).substr(1);
        const bool byPath = readByPath(path) || hint.size() > Assimp::Importer::MaxLenHint;
        const auto read = [&] {
            try {
                return byPath ? importer_.ReadFile(path, flags) : importer_.ReadFileFromMemory(bytes_.data(), bytes_.size(), flags, hint.c_str());
            } catch (...) {
                importer_.SetIOHandler(io);  // an exception left ReadFileFromMemory's own IOSystem in place of ours
                throw;
            }
        };
        parseInChild(path, read);
        try {
            scene_ = read();
        } catch (const std::exception& e) {
            fail(path, "cannot be read: " + assimpMessage(e.what()));
        }
        if (io->error) throw *io->error;  // a file it refers to outside the model's folder, missing or unreadable
        if (!scene_) fail(path, "cannot be read: " + assimpMessage(importer_.GetErrorString()));
        if (!scene_->mRootNode) fail(path, "has no nodes");
    }
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;

    const aiScene& scene() const { return *scene_; }

private:
    std::string path_;
    std::string bytes_;
    Assimp::Importer importer_;
    const aiScene* scene_ = nullptr;
};

glm::dmat4 matrixOf(const aiMatrix4x4& m) {
    // aiMatrix4x4 is row-major (a1..a4 the first row); glm is column-major
    return glm::dmat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4);
}

template <typename T>
std::optional<T> metadata(const aiScene& scene, const char* key) {
    if (!scene.mMetaData) return std::nullopt;
    T value{};
    if (!scene.mMetaData->Get(key, value)) return std::nullopt;
    return value;
}

/// keyray-from-file for an FBX file: its axes (UpAxis, FrontAxis, CoordAxis with their signs) turned to
/// keyray's (right +X, up +Y, front +Z) and its unit (UnitScaleFactor centimetres) to metres. Identity for
/// other formats: Assimp applies Collada's <up_axis> and <unit> to the root node itself.
glm::dmat4 keyrayFromFile(const std::string& path, const aiScene& scene) {
    const auto format = metadata<aiString>(scene, "SourceAsset_Format");
    if (!format || std::string(format->C_Str()).find("FBX") == std::string::npos) return glm::dmat4(1);
    auto axis = [&](const char* key, const char* signKey, int otherwise) {
        const int a = metadata<int32_t>(scene, key).value_or(otherwise);
        const int sign = metadata<int32_t>(scene, signKey).value_or(1);
        if (a < 0 || a > 2 || (sign != 1 && sign != -1))
            fail(path, std::string(key) + " " + std::to_string(a) + " (sign " + std::to_string(sign) + "): expected an axis 0, 1 or 2 and a sign 1 or -1");
        glm::dvec3 v(0);
        v[a] = sign;
        return v;
    };
    const glm::dvec3 right = axis("CoordAxis", "CoordAxisSign", 0), up = axis("UpAxis", "UpAxisSign", 1), front = axis("FrontAxis", "FrontAxisSign", 2);
    if (std::abs(glm::dot(right, up)) + std::abs(glm::dot(up, front)) + std::abs(glm::dot(right, front)) > 0)
        fail(path, "its CoordAxis, UpAxis and FrontAxis are not three different axes");
    // Rows: keyray's X is the file's right, Y its up, Z its front
    glm::dmat4 m(1);
    for (int c = 0; c < 3; ++c) {
        m[c][0] = right[c];
        m[c][1] = up[c];
        m[c][2] = front[c];
    }
    double centimetres = 1;
    if (const auto f = metadata<double>(scene, "UnitScaleFactor")) centimetres = *f;
    else if (const auto g = metadata<float>(scene, "UnitScaleFactor")) centimetres = *g;
    if (!std::isfinite(centimetres) || centimetres <= 0) fail(path, "UnitScaleFactor " + formatNumber(centimetres) + ": expected a positive number");
    return glm::scale(glm::dmat4(1), glm::dvec3(centimetres / 100)) * m;
}

bool finite(const aiVector3D& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// A texture of an Assimp material: an embedded image ("*0", or one an FBX carries under its file name)
/// read from memory, else a file resolved against the model's folder (backslashes read as slashes).
std::optional<TextureRef> textureOf(const std::string& path, const aiScene& scene, const aiMaterial& m, aiTextureType type,
                                    TextureColorSpace space, const std::string& what) {
    if (m.GetTextureCount(type) == 0) return std::nullopt;
    aiString name;
    unsigned uvIndex = 0;
    if (m.GetTexture(type, 0, &name, nullptr, &uvIndex) != AI_SUCCESS) return std::nullopt;
    TextureRef ref;
    ref.colorSpace = space;
    ref.texCoord = uvIndex == 1 ? 1 : 0;
    std::string file = name.C_Str();
    if (file.empty()) return std::nullopt;
    if (const aiTexture* embedded = scene.GetEmbeddedTexture(file.c_str())) {
        if (embedded->mHeight != 0) fail(path, what + " '" + escapeControl(file) + "': an uncompressed embedded texture (only encoded images are read)");
        const auto* bytes = reinterpret_cast<const unsigned char*>(embedded->pcData);
        ref.bytes = std::make_shared<std::vector<unsigned char>>(bytes, bytes + embedded->mWidth);
        std::string hint = embedded->achFormatHint;
        if (hint.empty() || hint.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789") != std::string::npos) hint = "png";
        ref.path = path + "#texture" + (file[0] == '*' ? file.substr(1) : fs::path(file).stem().string()) + "." + hint;
        ref.where = path + ": " + what + " " + escapeControl(file);
        return ref;
    }
    std::replace(file.begin(), file.end(), '\\', '/');
    ref.path = resolveModelTexture(path, file, what);
    ref.where = path + ": " + what + " " + file;
    return ref;
}

/// An Assimp material in the pbr kind's numbers: its PBR properties (base colour, metallic and roughness
/// factors, as glTF and newer FBX files give) where present, else the classic ones mapped as an .mtl's
/// (diffuse, specular and shininess, emissive, opacity); and its textures.
shapes::FileMaterial fileMaterial(const std::string& path, const aiScene& scene, const aiMaterial& m) {
    auto unit = [](double v, double lo, double hi, double otherwise) { return std::isfinite(v) ? std::clamp(v, lo, hi) : otherwise; };
    auto rgb = [&](const aiColor4D& c, double hi) { return glm::dvec3(unit(c.r, 0, hi, 0), unit(c.g, 0, hi, 0), unit(c.b, 0, hi, 0)); };
    shapes::FileMaterial f;
    aiString name;
    f.name = m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS ? name.C_Str() : "";
    aiColor4D c;
    float x = 0;
    if (m.Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS) {
        f.baseColor = rgb(c, 1);
        f.metallic = m.Get(AI_MATKEY_METALLIC_FACTOR, x) == AI_SUCCESS ? unit(x, 0, 1, 0) : 0;
        f.roughness = m.Get(AI_MATKEY_ROUGHNESS_FACTOR, x) == AI_SUCCESS ? unit(x, 0, 1, 0.5) : 0.5;
    } else {
        if (m.Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS) f.baseColor = rgb(c, 1);
        float strength = 1;
        m.Get(AI_MATKEY_SHININESS_STRENGTH, strength);
        if (m.Get(AI_MATKEY_COLOR_SPECULAR, c) == AI_SUCCESS) f.ior = iorOfSpecular(rgb(c, 1) * unit(strength, 0, 1, 1));
        // The shininess as an .mtl's Ns (Assimp's FBX reader derives a roughness factor of its own from it,
        // by another rule: the factor is used only without a shininess)
        if (m.Get(AI_MATKEY_SHININESS, x) == AI_SUCCESS) f.roughness = roughnessOfShininess(unit(x, 0, 1e6, 1));
        else if (m.Get(AI_MATKEY_ROUGHNESS_FACTOR, x) == AI_SUCCESS) f.roughness = unit(x, 0, 1, 0.5);
        if (m.Get(AI_MATKEY_METALLIC_FACTOR, x) == AI_SUCCESS) f.metallic = unit(x, 0, 1, 0);
    }
    if (m.Get(AI_MATKEY_COLOR_EMISSIVE, c) == AI_SUCCESS) {
        float intensity = 1;
        m.Get(AI_MATKEY_EMISSIVE_INTENSITY, intensity);
        f.emission = rgb(c, 1e9) * unit(intensity, 0, 1e9, 1);
    }
    if (m.Get(AI_MATKEY_TRANSMISSION_FACTOR, x) == AI_SUCCESS) f.transmission = unit(x, 0, 1, 0);
    if (m.Get(AI_MATKEY_OPACITY, x) == AI_SUCCESS) f.opacity = unit(x, 0, 1, 1);

    const std::string what = "material '" + escapeControl(f.name) + "'";
    MaterialTextures& t = f.textures;
    auto base = textureOf(path, scene, m, aiTextureType_BASE_COLOR, TextureColorSpace::Srgb, what + " base colour texture");
    if (!base) base = textureOf(path, scene, m, aiTextureType_DIFFUSE, TextureColorSpace::Srgb, what + " diffuse texture");
    if (base) t.params.push_back({"base_color", *base});
    if (auto e = textureOf(path, scene, m, aiTextureType_EMISSIVE, TextureColorSpace::Srgb, what + " emissive texture")) {
        t.params.push_back({"emission", *e});
        if (f.emission == glm::dvec3(0)) f.emission = glm::dvec3(1);  // the texture is the emission
    }
    if (auto n = textureOf(path, scene, m, aiTextureType_NORMALS, TextureColorSpace::Linear, what + " normal texture")) t.normalMap = NormalMap{*n, 1};
    if (auto a = textureOf(path, scene, m, aiTextureType_OPACITY, TextureColorSpace::Linear, what + " opacity texture")) {
        t.alpha.mode = AlphaMode::Mask;
        t.alpha.factor = f.opacity;
        t.alpha.texture = *a;
    } else if (f.opacity < 1) {
        t.alpha.mode = AlphaMode::Blend;
        t.alpha.factor = f.opacity;
    }
    return f;
}

/// Assimp's stand-ins for formats without materials (STL's "DefaultMaterial", PLY's unnamed grey): no
/// material of the file's own
bool isDefaultMaterial(const aiMaterial& m) {
    aiString name;
    if (m.Get(AI_MATKEY_NAME, name) != AI_SUCCESS) return true;
    const std::string text = name.C_Str();
    return text.empty() || text == AI_DEFAULT_MATERIAL_NAME;
}

/// Appends aiMesh \p index, transformed by \p m (object-from-mesh), to \p out: positions, normals (by the
/// inverse transpose), tangents, UV sets 0 and 1, vertex colours; missing attributes padded so each is
/// empty or one per position. Checks every number.
void appendMesh(const std::string& path, const aiScene& scene, unsigned index, const glm::dmat4& m, MeshData& out) {
    const aiMesh& mesh = *scene.mMeshes[index];
    const std::string what = "mesh " + std::to_string(index) + (mesh.mName.length ? " '" + escapeControl(mesh.mName.C_Str()) + "'" : std::string());
    if (!mesh.mVertices) fail(path, what + " has no positions");
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(m)));
    const auto base = unsigned(out.positions.size());
    const std::size_t before = out.positions.size();
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D& p = mesh.mVertices[v];
        if (!finite(p)) fail(path, what + ": vertex " + std::to_string(v) + " has a number that is not finite");
        out.positions.push_back(glm::vec3(m * glm::dvec4(p.x, p.y, p.z, 1)));
        glm::dvec3 n(0, 1, 0);
        if (mesh.mNormals && finite(mesh.mNormals[v])) n = normalMatrix * glm::dvec3(mesh.mNormals[v].x, mesh.mNormals[v].y, mesh.mNormals[v].z);
        const double length = glm::length(n);
        out.normals.push_back(length > 0 && std::isfinite(length) ? glm::vec3(n / length) : glm::vec3(0, 1, 0));
    }
    auto pad = [&](auto& list, auto value) {
        if (list.size() < before) list.resize(before, value);
    };
    for (int set = 0; set < 2; ++set)
        if (mesh.mTextureCoords[set]) {
            pad(out.attributes.uv[set], glm::vec2(0));
            for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
                const aiVector3D& uv = mesh.mTextureCoords[set][v];
                out.attributes.uv[set].push_back(std::isfinite(uv.x) && std::isfinite(uv.y) ? glm::vec2(uv.x, uv.y) : glm::vec2(0));
            }
        }
    if (mesh.mColors[0]) {
        pad(out.attributes.colors, glm::vec4(1));
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const aiColor4D& c = mesh.mColors[0][v];
            auto unit = [](float x) { return std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 1.0f; };
            out.attributes.colors.emplace_back(unit(c.r), unit(c.g), unit(c.b), unit(c.a));
        }
    }
    if (mesh.mTangents && mesh.mBitangents && mesh.mNormals) {
        pad(out.attributes.tangents, glm::vec4(1, 0, 0, 1));
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const glm::dvec3 t = glm::dmat3(m) * glm::dvec3(mesh.mTangents[v].x, mesh.mTangents[v].y, mesh.mTangents[v].z);
            const glm::dvec3 b = glm::dmat3(m) * glm::dvec3(mesh.mBitangents[v].x, mesh.mBitangents[v].y, mesh.mBitangents[v].z);
            const double length = glm::length(t);
            const glm::dvec3 n = out.normals[base + v];
            const bool ok = length > 0 && std::isfinite(length) && std::isfinite(glm::length(b));
            out.attributes.tangents.emplace_back(ok ? glm::vec3(t / length) : glm::vec3(1, 0, 0), glm::dot(glm::cross(n, t), b) < 0 ? -1.0f : 1.0f);
        }
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines were removed; nothing else is left
        for (unsigned k = 0; k < 3; ++k) {
            if (face.mIndices[k] >= mesh.mNumVertices) fail(path, what + ": face " + std::to_string(f) + " has index " + std::to_string(face.mIndices[k]) + ", out of range");
            out.indices.push_back(base + face.mIndices[k]);
        }
    }
    // Attributes this mesh lacks, where an earlier one had them
    const std::size_t after = out.positions.size();
    for (int set = 0; set < 2; ++set)
        if (!out.attributes.uv[set].empty()) out.attributes.uv[set].resize(after, glm::vec2(0));
    if (!out.attributes.colors.empty()) out.attributes.colors.resize(after, glm::vec4(1));
    if (!out.attributes.tangents.empty()) out.attributes.tangents.resize(after, glm::vec4(1, 0, 0, 1));
}

/// Every node with the transform from it to the file's root, parents before children
void visitNodes(const aiNode& node, const glm::dmat4& rootFromParent, const std::function<void(const aiNode&, const glm::dmat4&)>& visit,
                int depth = 0) {
    if (depth > 1000) throw Error(ErrorKind::Data, std::string("the node hierarchy is more than 1000 deep"));
    const glm::dmat4 rootFromNode = rootFromParent * matrixOf(node.mTransformation);
    visit(node, rootFromNode);
    for (unsigned c = 0; c < node.mNumChildren; ++c)
        if (node.mChildren[c]) visitNodes(*node.mChildren[c], rootFromNode, visit, depth + 1);
}

void requireTriangles(const std::string& path, const MeshData& mesh) {
    if (mesh.indices.empty()) fail(path, "has no triangles");
}

/// The mesh of one material's triangles, or of every material's
std::shared_ptr<MeshData> meshOfNodes(const std::string& path, const aiScene& scene, const glm::dmat4& keyrayFromRoot, std::optional<unsigned> material) {
    auto mesh = std::make_shared<MeshData>();
    try {
        visitNodes(*scene.mRootNode, keyrayFromRoot, [&](const aiNode& node, const glm::dmat4& m) {
            for (unsigned i = 0; i < node.mNumMeshes; ++i) {
                const unsigned index = node.mMeshes[i];
                if (index >= scene.mNumMeshes) fail(path, "a node names mesh " + std::to_string(index) + ", which does not exist");
                if (!material || scene.mMeshes[index]->mMaterialIndex == *material) appendMesh(path, scene, index, m, *mesh);
            }
        });
    } catch (const Error& e) {
        if (std::string(e.what()).rfind(path, 0) == 0) throw;
        fail(path, e.what());
    }
    return mesh;
}

/// The skin of aiMesh \p index as a Deformer of \p base: its bones the joints (the objects of the nodes
/// they name), their offset matrices (mesh from bone space at bind time, inverted) the inverse bind
/// matrices, and per vertex its 4 strongest weights (8 where a vertex has more than 4), normalised.
std::shared_ptr<const Deformer> skinOf(const std::string& path, const aiScene& scene, unsigned index, const std::shared_ptr<const MeshData>& base,
                                       const std::map<std::string, int>& objectOfName, int space) {
    const aiMesh& mesh = *scene.mMeshes[index];
    const std::string what = "mesh " + std::to_string(index) + (mesh.mName.length ? " '" + escapeControl(mesh.mName.C_Str()) + "'" : std::string());
    if (mesh.mNumBones > 65536) fail(path, what + ": more than 65536 bones");
    auto skin = std::make_shared<Skin>();
    std::vector<std::vector<std::pair<float, std::uint16_t>>> influences(mesh.mNumVertices);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
        const aiBone* bone = mesh.mBones[b];
        if (!bone) fail(path, what + ": bone " + std::to_string(b) + " is missing");
        const std::string name = escapeControl(bone->mName.C_Str());
        const auto joint = objectOfName.find(bone->mName.C_Str());
        if (joint == objectOfName.end()) fail(path, what + ": bone '" + name + "' names no node");
        const glm::dmat4 inverseBind = matrixOf(bone->mOffsetMatrix);
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(glm::dot(inverseBind[c], inverseBind[c]))) fail(path, what + ": bone '" + name + "': an offset matrix that is not finite");
        skin->joints.push_back(joint->second);
        skin->inverseBind.push_back(inverseBind);
        for (unsigned w = 0; w < bone->mNumWeights; ++w) {
            const aiVertexWeight& weight = bone->mWeights[w];
            if (weight.mVertexId >= mesh.mNumVertices)
                fail(path, what + ": bone '" + name + "' weighs vertex " + std::to_string(weight.mVertexId) + ", out of range");
            if (!std::isfinite(weight.mWeight) || weight.mWeight < 0) fail(path, what + ": bone '" + name + "': a weight that is not a finite number >= 0");
            if (weight.mWeight > 0) influences[weight.mVertexId].push_back({weight.mWeight, std::uint16_t(b)});
        }
    }
    auto weights = std::make_shared<SkinWeights>();
    weights->influences = 4;
    for (const auto& list : influences)
        if (list.size() > 4) weights->influences = 8;
    const auto per = std::size_t(weights->influences);
    weights->joints.assign(influences.size() * per, 0);
    weights->weights.assign(influences.size() * per, 0.0f);
    for (std::size_t v = 0; v < influences.size(); ++v) {
        auto& list = influences[v];
        std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        list.resize(std::min(list.size(), per));
        float sum = 0;
        for (const auto& [w, joint] : list) sum += w;
        if (!(sum > 0)) {
            weights->weights[v * per] = 1;  // no weight at all: it follows the first bone
            continue;
        }
        for (std::size_t k = 0; k < list.size(); ++k) {
            weights->joints[v * per + k] = list[k].second;
            weights->weights[v * per + k] = list[k].first / sum;
        }
    }
    auto deformer = std::make_shared<Deformer>();
    deformer->base = base;
    deformer->skin = skin;
    deformer->skinWeights = weights;
    deformer->space = space;  // the joints place the mesh, in the import root's space
    return deformer;
}

std::string nodeName(const aiNode& node, std::size_t index) {
    return node.mName.length ? escapeControl(node.mName.C_Str()) : "node" + std::to_string(index);
}

}  // namespace

bool isAssimpFormat(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext.empty() || ext == ".obj" || ext == ".bpt" || ext == ".gltf" || ext == ".glb") return false;
    static const Assimp::Importer importer;
    return importer.IsExtensionSupported(ext);
}

std::shared_ptr<const MeshData> loadAssimpMesh(const std::string& path, const shapes::Smoothing& smoothing) {
    const Reader reader(path, smoothing);
    const aiScene& scene = reader.scene();
    const glm::dmat4 keyrayFromRoot = keyrayFromFile(path, scene);
    std::shared_ptr<MeshData> whole = meshOfNodes(path, scene, keyrayFromRoot, std::nullopt);
    requireTriangles(path, *whole);
    // The materials the triangles use, in order of first use, each a part when there are several
    std::vector<unsigned> used;
    std::map<unsigned, std::size_t> triangles;
    visitNodes(*scene.mRootNode, glm::dmat4(1), [&](const aiNode& node, const glm::dmat4&) {
        for (unsigned i = 0; i < node.mNumMeshes; ++i) {
            const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
            if (std::find(used.begin(), used.end(), mesh.mMaterialIndex) == used.end()) used.push_back(mesh.mMaterialIndex);
            triangles[mesh.mMaterialIndex] += mesh.mNumFaces;
        }
    });
    auto materialOf = [&](unsigned index) -> std::optional<shapes::FileMaterial> {
        if (index >= scene.mNumMaterials || !scene.mMaterials[index] || isDefaultMaterial(*scene.mMaterials[index])) return std::nullopt;
        return fileMaterial(path, scene, *scene.mMaterials[index]);
    };
    const auto most = std::max_element(triangles.begin(), triangles.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    if (most != triangles.end())
        if (const auto m = materialOf(most->first)) whole->defaultColor = m->baseColor;
    if (used.size() == 1) {
        whole->material = materialOf(used[0]);
    } else {
        for (unsigned id : used) whole->parts.push_back({materialOf(id), meshOfNodes(path, scene, keyrayFromRoot, id)});
    }
    return whole;
}

std::vector<ModelClip> assimpClips(const std::string& path) {
    const Reader reader(path, {});
    const aiScene& scene = reader.scene();
    std::vector<ModelClip> clips;
    for (unsigned a = 0; a < scene.mNumAnimations; ++a) {
        const aiAnimation& animation = *scene.mAnimations[a];
        const double ticks = animation.mTicksPerSecond > 0 ? animation.mTicksPerSecond : 25;  // Assimp's documented default
        clips.push_back({animation.mName.length ? escapeControl(animation.mName.C_Str()) : "clip" + std::to_string(a), animation.mDuration / ticks});
    }
    return clips;
}

std::vector<ObjectDesc> importAssimp(const std::string& path, const std::string& prefix, int parentIndex, int firstIndex, const std::string& animationName) {
    const Reader reader(path, {});
    const aiScene& scene = reader.scene();
    const glm::dmat4 keyrayFromRoot = keyrayFromFile(path, scene);

    std::vector<ObjectDesc> objects;
    std::map<const aiNode*, int> objectOfNode;  // -> index into the scene's objects
    std::map<std::string, std::size_t> nameCount;
    std::map<std::string, int> objectOfName;    // a node name -> its object, for the animation channels
    std::map<unsigned, std::shared_ptr<const MeshData>> meshes;
    std::map<unsigned, MaterialDesc> materials;
    std::size_t nodeIndex = 0;
    std::vector<std::pair<std::size_t, unsigned>> skinned;  // (object, aiMesh) of the meshes with bones
    auto trs = [&](ObjectDesc& o, const glm::dmat4& m, const std::string& node) {
        glm::dvec3 t(0), s(1), skew;
        glm::dvec4 perspective;
        glm::dquat r(1, 0, 0, 0);
        if (!glm::decompose(m, s, r, t, skew, perspective) || !std::isfinite(glm::dot(t, t) + glm::dot(s, s) + r.w + r.x + r.y + r.z) ||
            s.x == 0 || s.y == 0 || s.z == 0)
            fail(path, "node '" + node + "': its transformation does not decompose into translation, rotation and scale");
        try {
            o.position = Vec3Channel(t);
            o.orientation = QuatChannel(glm::normalize(r));
            o.scale = Vec3Channel(s);
        } catch (const anim::ChannelError& e) {
            fail(path, "node '" + node + "': " + e.what());
        }
    };
    try {
        std::function<void(const aiNode&, int, int)> visit = [&](const aiNode& node, int parent, int depth) {
            if (depth > 1000) fail(path, "the node hierarchy is more than 1000 deep");
            std::string name = nodeName(node, nodeIndex++);
            const std::size_t seen = nameCount[name]++;
            const std::string unique = seen ? name + "~" + std::to_string(seen + 1) : name;  // Assimp's names may repeat
            ObjectDesc o;
            o.name = prefix + "/" + unique;
            o.shape.kind = shapes::Empty{};
            o.parent = parent;
            // The root node carries the file's axes and unit
            trs(o, parent == parentIndex ? keyrayFromRoot * matrixOf(node.mTransformation) : matrixOf(node.mTransformation), unique);
            const int self = firstIndex + int(objects.size());
            objectOfNode[&node] = self;
            if (!objectOfName.count(node.mName.C_Str())) objectOfName[node.mName.C_Str()] = self;
            objects.push_back(std::move(o));
            for (unsigned i = 0; i < node.mNumMeshes; ++i) {
                const unsigned index = node.mMeshes[i];
                if (index >= scene.mNumMeshes) fail(path, "node '" + unique + "' names mesh " + std::to_string(index) + ", which does not exist");
                auto& built = meshes[index];
                if (!built) {
                    auto data = std::make_shared<MeshData>();
                    appendMesh(path, scene, index, glm::dmat4(1), *data);
                    built = data;
                }
                if (built->indices.empty()) continue;  // points or lines only
                ObjectDesc part;
                part.name = objects[std::size_t(self - firstIndex)].name + (node.mNumMeshes > 1 ? "#" + std::to_string(i) : "#mesh");
                shapes::Mesh shape;
                shape.file = path + "#" + std::to_string(index);
                shape.mesh = built;
                part.shape.kind = shape;
                part.parent = self;
                const unsigned m = scene.mMeshes[index]->mMaterialIndex;
                if (!materials.count(m)) {
                    MaterialDesc material;
                    if (m < scene.mNumMaterials && scene.mMaterials[m] && !isDefaultMaterial(*scene.mMaterials[m])) {
                        const shapes::FileMaterial f = fileMaterial(path, scene, *scene.mMaterials[m]);
                        material.kind = pbrMaterial(f);
                        material.textures = f.textures;
                    }
                    materials[m] = material;
                }
                part.material = materials[m];
                if (scene.mMeshes[index]->mNumBones > 0) skinned.push_back({objects.size(), index});
                objects.push_back(std::move(part));
            }
            for (unsigned c = 0; c < node.mNumChildren; ++c)
                if (node.mChildren[c]) visit(*node.mChildren[c], self, depth + 1);
        };
        visit(*scene.mRootNode, parentIndex, 0);
    } catch (const Error& e) {
        if (std::string(e.what()).rfind(path, 0) == 0) throw;
        fail(path, e.what());
    }

    // Skins, once the joints' objects are known (a skin is shared by the objects of one mesh)
    std::map<unsigned, std::shared_ptr<const Deformer>> skins;
    for (const auto& [object, index] : skinned) {
        auto& deformer = skins[index];
        if (!deformer) {
            deformer = skinOf(path, scene, index, objects[object].shape.mesh(), objectOfName, parentIndex);
            checkDeformer(*deformer, std::size_t(firstIndex) + objects.size(), path + ": mesh " + std::to_string(index));
        }
        objects[object].deformer = deformer;
    }

    // The clip: the first, none, or the one named
    if (animationName == "none" || scene.mNumAnimations == 0) {
        if (!animationName.empty() && animationName != "none") throw ClipError(path + ": has no animation '" + escapeControl(animationName) + "' (it has none)");
        return objects;
    }
    const aiAnimation* clip = scene.mAnimations[0];
    if (!animationName.empty()) {
        clip = nullptr;
        std::string names;
        for (const ModelClip& c : assimpClips(path)) names += (names.empty() ? "" : ", ") + ("'" + c.name + "'");
        std::vector<std::string> fileNames;
        for (unsigned a = 0; a < scene.mNumAnimations; ++a) fileNames.push_back(escapeControl(scene.mAnimations[a]->mName.C_Str()));
        if (const std::optional<std::size_t> a = findClip(fileNames, animationName)) clip = scene.mAnimations[*a];
        if (!clip) throw ClipError(path + ": has no animation '" + escapeControl(animationName) + "' (it has " + names + ")");
    }
    const double ticks = clip->mTicksPerSecond > 0 ? clip->mTicksPerSecond : 25;
    const anim::ChannelOptions hold{anim::Interpolation::Linear, anim::Extrapolation::Hold, anim::Extrapolation::Hold};
    for (unsigned c = 0; c < clip->mNumChannels; ++c) {
        const aiNodeAnim& channel = *clip->mChannels[c];
        const auto found = objectOfName.find(channel.mNodeName.C_Str());
        const std::string node = escapeControl(channel.mNodeName.C_Str());
        if (found == objectOfName.end()) fail(path, "an animation channel targets node '" + node + "', which does not exist");
        ObjectDesc& o = objects[std::size_t(found->second - firstIndex)];
        // The root's channels are in the file's axes: keyray's are the conversion times them
        const bool root = o.parent == parentIndex;
        const glm::dmat4 convert = root ? keyrayFromRoot : glm::dmat4(1);
        glm::dvec3 convertScale(1), skew;
        glm::dvec4 perspective;
        glm::dquat convertRotation(1, 0, 0, 0);
        glm::dvec3 convertTranslation(0);
        glm::decompose(convert, convertScale, convertRotation, convertTranslation, skew, perspective);
        auto time = [&](double t, const char* what, unsigned k) {
            if (!std::isfinite(t)) fail(path, "node '" + node + "' " + what + " key " + std::to_string(k) + ": a time that is not finite");
            return t / ticks;
        };
        try {
            if (channel.mNumPositionKeys > 0) {
                std::vector<anim::Key<glm::dvec3>> keys;
                for (unsigned k = 0; k < channel.mNumPositionKeys; ++k) {
                    const aiVectorKey& key = channel.mPositionKeys[k];
                    if (!finite(key.mValue)) fail(path, "node '" + node + "' position key " + std::to_string(k) + ": a number that is not finite");
                    anim::Key<glm::dvec3> out;
                    out.time = time(key.mTime, "position", k);
                    out.value = glm::dvec3(convert * glm::dvec4(key.mValue.x, key.mValue.y, key.mValue.z, 1));
                    keys.push_back(out);
                }
                o.position = Vec3Channel(keys, hold);
            }
            if (channel.mNumRotationKeys > 0) {
                std::vector<anim::QuatKey> keys;
                for (unsigned k = 0; k < channel.mNumRotationKeys; ++k) {
                    const aiQuatKey& key = channel.mRotationKeys[k];
                    const glm::dquat q(key.mValue.w, key.mValue.x, key.mValue.y, key.mValue.z);
                    if (!std::isfinite(q.w + q.x + q.y + q.z)) fail(path, "node '" + node + "' rotation key " + std::to_string(k) + ": a number that is not finite");
                    keys.push_back({time(key.mTime, "rotation", k), convertRotation * q, anim::Interpolation::Linear});
                }
                o.orientation = QuatChannel(keys, hold);
            }
            if (channel.mNumScalingKeys > 0) {
                std::vector<anim::Key<glm::dvec3>> keys;
                for (unsigned k = 0; k < channel.mNumScalingKeys; ++k) {
                    const aiVectorKey& key = channel.mScalingKeys[k];
                    if (!finite(key.mValue) || key.mValue.x == 0 || key.mValue.y == 0 || key.mValue.z == 0)
                        fail(path, "node '" + node + "' scaling key " + std::to_string(k) + ": expected finite numbers other than 0");
                    anim::Key<glm::dvec3> out;
                    out.time = time(key.mTime, "scaling", k);
                    out.value = convertScale * glm::dvec3(key.mValue.x, key.mValue.y, key.mValue.z);
                    keys.push_back(out);
                }
                o.scale = Vec3Channel(keys, hold);
            }
        } catch (const anim::ChannelError& e) {
            fail(path, "node '" + node + "' animation: " + e.what());
        }
    }
    return objects;
}

std::shared_ptr<const MeshData> uprightMesh(const std::shared_ptr<const MeshData>& mesh, const std::string& up) {
    const glm::dvec3 degrees = uprightRotation(up);
    if (!mesh || degrees == glm::dvec3(0)) return mesh;
    const glm::dmat3 r = glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(degrees.z), glm::dvec3(0, 0, 1)) *
                                    glm::rotate(glm::dmat4(1.0), glm::radians(degrees.y), glm::dvec3(0, 1, 0)) *
                                    glm::rotate(glm::dmat4(1.0), glm::radians(degrees.x), glm::dvec3(1, 0, 0)));
    auto turned = std::make_shared<MeshData>(*mesh);
    // Quarter turns: rounded, so that an axis maps exactly onto an axis
    auto turn = [&](const glm::vec3& v) {
        glm::dvec3 out(0);
        for (int row = 0; row < 3; ++row)
            for (int col = 0; col < 3; ++col) out[row] += std::round(r[col][row]) * double(v[col]);
        return glm::vec3(out);
    };
    for (glm::vec3& p : turned->positions) p = turn(p);
    for (glm::vec3& n : turned->normals) n = turn(n);
    for (glm::vec4& t : turned->attributes.tangents) t = glm::vec4(turn(glm::vec3(t)), t.w);
    for (shapes::MeshPart& part : turned->parts) part.mesh = uprightMesh(part.mesh, up);
    return turned;
}

glm::dvec3 uprightRotation(const std::string& up) {
    if (up == "z") return {-90, 0, 0};
    if (up == "-z") return {90, 0, 0};
    if (up == "-y") return {180, 0, 0};
    if (up == "x") return {0, 0, 90};
    if (up == "-x") return {0, 0, -90};
    return glm::dvec3(0);
}

}  // namespace keyray::scene
