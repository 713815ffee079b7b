// Where keyray may read and write: a model's references stay in its folder tree (symlinks and `..`
// resolved), the --confine folder, and what messages may quote of a file.

#include <keyray/core/error.hpp>
#include <keyray/core/paths.hpp>
#include <keyray/core/text.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace keyray {
namespace {

namespace fs = std::filesystem;

/// A fresh folder tree: root/model/{model.gltf, data.bin, sub/more.bin, in.bin -> data.bin,
/// out.bin -> ../secret.txt}, root/secret.txt
class PathsTest : public ::testing::Test {
protected:
    void SetUp() override {
        root_ = fs::temp_directory_path() / ("keyray-paths-" + std::to_string(getpid()) + "-" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(root_);
        fs::create_directories(root_ / "model" / "sub");
        for (const char* name : {"model/model.gltf", "model/data.bin", "model/sub/more.bin", "secret.txt"}) std::ofstream(root_ / name) << "x";
        fs::create_symlink("data.bin", root_ / "model" / "in.bin");
        fs::create_symlink("../secret.txt", root_ / "model" / "out.bin");
        model_ = (root_ / "model" / "model.gltf").string();
    }
    void TearDown() override {
        setConfinement("");
        fs::remove_all(root_);
    }

    /// The error resolveModelReference throws for \p reference, as "KIND: message"
    std::string refusal(const std::string& reference) const {
        try {
            resolveModelReference(model_, reference, "buffer");
        } catch (const Error& e) {
            return std::string(e.kind() == ErrorKind::Data ? "65" : e.kind() == ErrorKind::MissingInput ? "66" : "?") + ": " + e.what();
        }
        return "accepted";
    }

    fs::path root_;
    std::string model_;
};

TEST_F(PathsTest, ReferencesInsideTheModelsFolderTreeResolve) {
    EXPECT_EQ(resolveModelReference(model_, "data.bin", "buffer"), fs::canonical(root_ / "model" / "data.bin").string());
    EXPECT_EQ(resolveModelReference(model_, "sub/../sub/more.bin", "buffer"), fs::canonical(root_ / "model" / "sub" / "more.bin").string());
    // A symlink that stays inside is followed
    EXPECT_EQ(resolveModelReference(model_, "in.bin", "buffer"), fs::canonical(root_ / "model" / "data.bin").string());
}

TEST_F(PathsTest, AReferenceLeavingTheFolderIsRefusedByName) {
    const std::string outside = " is outside the model's folder (references stay inside it)";
    EXPECT_EQ(refusal("../secret.txt"), "65: " + model_ + ": buffer '../secret.txt'" + outside);
    EXPECT_EQ(refusal("sub/../../secret.txt"), "65: " + model_ + ": buffer 'sub/../../secret.txt'" + outside);
    const std::string absolute = (root_ / "secret.txt").string();
    EXPECT_EQ(refusal(absolute), "65: " + model_ + ": buffer '" + absolute + "'" + outside);
    EXPECT_EQ(refusal("out.bin"), "65: " + model_ + ": buffer 'out.bin'" + outside);  // a symlink pointing out
    EXPECT_EQ(refusal("/proc/self/environ"), "65: " + model_ + ": buffer '/proc/self/environ'" + outside);
}

TEST_F(PathsTest, AMissingOrOddReferenceIsAMissingInput) {
    EXPECT_EQ(refusal("missing.bin"), "66: " + model_ + ": buffer 'missing.bin': no such file");
    EXPECT_EQ(refusal("sub"), "66: " + model_ + ": buffer 'sub': is a folder, not a file");
}

TEST_F(PathsTest, ConfinementRefusesReadsAndWritesOutsideItsFolder) {
    setConfinement((root_ / "model").string());
    EXPECT_EQ(confinement(), fs::canonical(root_ / "model").string());
    EXPECT_NO_THROW(checkRead((root_ / "model" / "data.bin").string()));
    EXPECT_NO_THROW(checkWrite((root_ / "model" / "new" / "frame.png").string()));  // not there yet: its folder is
    const std::string secret = (root_ / "secret.txt").string(), link = (root_ / "model" / "out.bin").string();
    for (const std::string& path : {secret, link, (root_ / "model" / ".." / "secret.txt").string()}) {
        try {
            checkRead(path);
            ADD_FAILURE() << path;
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), ErrorKind::NotPermitted);
            EXPECT_EQ(std::string(e.what()), path + ": reading outside the confinement folder " + confinement() + " (--confine)");
        }
    }
    EXPECT_THROW(checkWrite((root_ / "elsewhere.png").string()), Error);
    // The command line's -o opens its folder for writing (and reading back)
    allowWrites(root_.string());
    EXPECT_NO_THROW(checkWrite((root_ / "elsewhere.png").string()));
    // None after it is lifted
    setConfinement("");
    EXPECT_NO_THROW(checkRead(secret));
    EXPECT_THROW(setConfinement((root_ / "missing").string()), Error);
}

TEST_F(PathsTest, ReadableFilesAreRegularAndThere) {
    EXPECT_NO_THROW(requireReadableFile((root_ / "model" / "data.bin").string()));
    const std::string folder = (root_ / "model").string();
    EXPECT_THROW(requireReadableFile(folder), Error);
    try {
        requireReadableFile("/dev/zero");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "/dev/zero: is not a regular file");
        EXPECT_EQ(e.kind(), ErrorKind::MissingInput);
    }
}

TEST(Text, ExcerptsAreShortEscapedAndNeverBinary) {
    EXPECT_EQ(excerpt("3 3"), "'3 3'");
    EXPECT_EQ(excerpt("0123456789abcdefghijKLMNOP"), "'0123456789abcdefghij...'");
    EXPECT_EQ(excerpt("1 2 3\r"), "'1 2 3'");
    EXPECT_EQ(excerpt(std::string("PATH=/bin\0HOME=/root", 20)), "binary data");
    EXPECT_EQ(excerpt("0 0 \x1b[2J"), "binary data");
    EXPECT_EQ(excerpt("caf\xc3\xa9"), "'caf\\xc3\\xa9'");
    EXPECT_EQ(escapeControl("a\x1b[31mb\nc", true), "a\\x1b[31mb\nc");
    EXPECT_EQ(escapeControl("a\nb"), "a\\x0ab");
}

}  // namespace
}  // namespace keyray
