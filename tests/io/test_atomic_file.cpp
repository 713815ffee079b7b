// Atomic writes (checked writes, no temporary left on failure), stale temporaries, what counts as
// an existing image, and the metadata keyray stores beside the pixels.

#include "../cli/cli_runner.hpp"

#include <keyray/core/error.hpp>
#include <keyray/core/paths.hpp>
#include <keyray/io/atomic_file.hpp>
#include <keyray/io/image_file.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebufalgo.h>

#include <cerrno>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <utime.h>

namespace keyray::io {
namespace {

using cli::testing::names;
using cli::testing::readBytes;
using cli::testing::TempFolder;
namespace fs = std::filesystem;

/// A PID that no process has: a child that has exited and been reaped.
pid_t deadPid() {
    const pid_t child = fork();
    if (child == 0) _exit(0);
    waitpid(child, nullptr, 0);
    return child;
}

TEST(AtomicFile, WritesTheWholeFileAndLeavesNoTemporary) {
    TempFolder dir("atomic");
    writeFileAtomically(dir.file("a.bin"), "hello", 5);
    writeFileAtomically(dir.file("a.bin"), "replaced", 8);
    EXPECT_EQ(readBytes(dir.file("a.bin")), "replaced");
    EXPECT_EQ(names(dir.path()), std::vector<std::string>{"a.bin"});
    // Unpredictable names: two temporaries of one file differ
    EXPECT_NE(temporaryPath(dir.file("a.png")), temporaryPath(dir.file("a.png")));
    EXPECT_EQ(fs::path(temporaryPath(dir.file("f_0001.png"))).filename().string().rfind(".f_0001.tmp" + std::to_string(getpid()) + "-", 0), 0u);
}

TEST(AtomicFile, ASymlinkAtTheDestinationIsReplacedNeverWrittenThrough) {
    // Another user's symlink in a shared folder, pointing at a file a root render must not overwrite
    TempFolder dir("symlink");
    const std::string victim = dir.write("victim.txt", "precious");
    fs::create_symlink(victim, dir.file("f_0001.png"));
    writeFileAtomically(dir.file("f_0001.png"), "frame", 5);
    EXPECT_EQ(readBytes(victim), "precious");
    EXPECT_FALSE(fs::is_symlink(dir.file("f_0001.png")));
    EXPECT_EQ(readBytes(dir.file("f_0001.png")), "frame");
    // The temporary is opened O_CREAT | O_EXCL | O_NOFOLLOW: a file or symlink planted under its name is
    // never opened (checked here on the name keyray would use, planted as a symlink)
    const std::string planted = temporaryPath(dir.file("g.png"));
    fs::create_symlink(victim, planted);
    EXPECT_LT(::open(planted.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666), 0);
    EXPECT_EQ(errno, EEXIST);
    EXPECT_EQ(readBytes(victim), "precious");
}

TEST(AtomicFile, UnderConfinementAWriteOutsideTheFolderIsRefused) {
    TempFolder inside("confined"), outside("outside");
    setConfinement(inside.path().string());
    writeFileAtomically(inside.file("a.bin"), "in", 2);
    try {
        writeFileAtomically(outside.file("a.bin"), "out", 3);
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::NotPermitted);
        EXPECT_EQ(std::string(e.what()), outside.file("a.bin") + ": writing outside the confinement folder " + confinement() + " (--confine)");
    }
    setConfinement("");
    EXPECT_EQ(names(outside.path()), std::vector<std::string>{});
    EXPECT_EQ(readBytes(inside.file("a.bin")), "in");
}

TEST(AtomicFile, AShortWriteIsAnIoErrorAndTheEarlierFileStays) {
    TempFolder dir("short");
    const std::string path = dir.file("a.bin");
    writeFileAtomically(path, "good", 4);
    // A file size limit makes write(2) stop short and then fail (EFBIG), as a full disk does
    rlimit saved{};
    getrlimit(RLIMIT_FSIZE, &saved);
    const auto previous = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 100;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    const std::string big(1000, 'x');
    std::string message;
    ErrorKind kind = ErrorKind::Internal;
    try {
        writeFileAtomically(path, big.data(), big.size());
    } catch (const Error& e) {
        message = e.what();
        kind = e.kind();
    }
    setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previous);
    EXPECT_EQ(kind, ErrorKind::Io);
    EXPECT_EQ(message, path + ": write failed after 100 of 1000 bytes: File too large (the earlier file, if any, is unchanged)");
    EXPECT_EQ(readBytes(path), "good");
    EXPECT_EQ(names(dir.path()), std::vector<std::string>{"a.bin"});
}

TEST(AtomicFile, AFolderInTheWayIsAnIoErrorAndNoTemporaryStays) {
    TempFolder dir("folder");
    fs::create_directories(dir.file("f_0001.png/inside"));
    try {
        writeFileAtomically(dir.file("f_0001.png"), "x", 1);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Io);
        EXPECT_EQ(std::string(e.what()), dir.file("f_0001.png") + ": cannot rename the finished file into place: a folder is in the way");
    }
    EXPECT_EQ(names(dir.path()), std::vector<std::string>{"f_0001.png"});
}

TEST(AtomicFile, RemovesOnlyStaleTemporariesOfThePattern) {
    TempFolder dir("stale");
    const std::string dead = std::to_string(deadPid()), live = std::to_string(getpid());
    const std::string killed = ".f_0001.tmp" + dead + "-0123456789abcdef.png";  // its process is gone
    const std::string oldLive = ".f_0002.tmp" + live + "-0123456789abcdef.png";  // a live PID, but two minutes old
    const std::string running = ".f_0003.tmp" + live + "-0123456789abcdef.png";  // a concurrent run's: kept
    const std::string older = ".f_0004.tmp" + dead + "-7.png";                   // keyray 0.1's counter naming
    // The same dead PID in a name made on another machine (a shared folder): its process may be alive
    // there, so only age makes it stale
    const std::string elsewhere = ".f_0006.tmp" + dead + "-h00000000-0123456789abcdef.png";
    const std::string elsewhereOld = ".f_0007.tmp" + dead + "-h00000000-0123456789abcdef.png";
    // The same, made here: the tag of this machine, read from a temporary name made now
    const std::string ownName = fs::path(temporaryPath(dir.file("f_0008.png"))).filename().string();
    const std::string hereDead = ".f_0008.tmp" + dead + ownName.substr(ownName.find("-h"), 10) + "-0123456789abcdef.png";
    for (const std::string& name : {killed, oldLive, running, older, elsewhere, elsewhereOld, hereDead, std::string(".g_0001.tmp") + dead + "-01.png",
                                    ".f_0001.tmp" + dead + "-01.exr", std::string(".f_0001.notes"), std::string("f_0001.png")})
        dir.write(name, "partial");
    const time_t twoMinutesAgo = time(nullptr) - 120;
    const utimbuf times{twoMinutesAgo, twoMinutesAgo};
    utime(dir.file(oldLive).c_str(), &times);
    utime(dir.file(elsewhereOld).c_str(), &times);
    fs::create_symlink(dir.file("f_0001.png"), dir.file(".f_0005.tmp" + dead + "-01.png"));  // not a regular file: kept

    std::vector<std::string> removed = removeStaleTemporaries(dir.file("f_####.png"));
    std::sort(removed.begin(), removed.end());
    std::vector<std::string> expected{dir.file(killed), dir.file(oldLive), dir.file(older), dir.file(elsewhereOld), dir.file(hereDead)};
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(removed, expected);
    EXPECT_TRUE(fs::exists(dir.file(running)));
    EXPECT_TRUE(fs::exists(dir.file(elsewhere)));
    EXPECT_TRUE(fs::exists(dir.file(".g_0001.tmp" + dead + "-01.png")));
    EXPECT_TRUE(fs::exists(dir.file(".f_0001.tmp" + dead + "-01.exr")));
    EXPECT_TRUE(fs::exists(dir.file(".f_0001.notes")));
    EXPECT_TRUE(fs::is_symlink(dir.file(".f_0005.tmp" + dead + "-01.png")));
    EXPECT_TRUE(removeStaleTemporaries(dir.file("missing/f_####.png")).empty());
}

TEST(ImageFile, MetadataIsStoredBesideThePixelsAndExistingImagesAreClassified) {
    TempFolder dir("inspect");
    OIIO::ImageBuf image(OIIO::ImageSpec(8, 4, 3, OIIO::TypeDesc::FLOAT));
    const float grey[3] = {0.5f, 0.5f, 0.5f};
    OIIO::ImageBufAlgo::fill(image, grey);
    for (const std::string ext : {".png", ".exr"}) {
        const std::string path = dir.file("f" + ext);
        writeImageAtomically(image, path, ext == ".png" ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::HALF, {}, {{"keyray:provenance", "frame=1; spp=2"}});
        const ExistingImage found = inspectImage(path, "keyray:provenance");
        EXPECT_EQ(found.state, ExistingImage::State::Image) << ext;
        EXPECT_EQ(found.attribute, "frame=1; spp=2") << ext;
        OIIO::ImageBuf back(path);
        ASSERT_TRUE(back.read()) << ext;
        EXPECT_EQ(OIIO::ImageBufAlgo::compare(back, image, 0.003f, 0.003f).nfail, 0u) << ext;
    }
    EXPECT_EQ(inspectImage(dir.file("none.png"), "keyray:provenance").state, ExistingImage::State::Missing);
    fs::create_directory(dir.file("folder.png"));
    const ExistingImage folder = inspectImage(dir.file("folder.png"), "keyray:provenance");
    EXPECT_EQ(folder.state, ExistingImage::State::NotAFile);
    EXPECT_EQ(folder.what, "a folder");
    fs::create_symlink(dir.file("f.png"), dir.file("link.png"));
    EXPECT_EQ(inspectImage(dir.file("link.png"), "keyray:provenance").what, "a symbolic link");
    dir.write("empty.png", "");
    const ExistingImage empty = inspectImage(dir.file("empty.png"), "keyray:provenance");
    EXPECT_EQ(empty.state, ExistingImage::State::Unreadable);
    EXPECT_EQ(empty.what, "it is empty (0 bytes)");
    // A truncated PNG (its header and metadata whole, its pixels cut short) is no finished image
    const std::string whole = readBytes(dir.file("f.png"));
    dir.write("cut.png", whole.substr(0, whole.size() - 20));
    EXPECT_EQ(inspectImage(dir.file("cut.png"), "keyray:provenance").state, ExistingImage::State::Unreadable);
    EXPECT_EQ(inspectImage(dir.file("cut.png"), "keyray:provenance", false).state, ExistingImage::State::Image);
}

}  // namespace
}  // namespace keyray::io
