// The integration kits of deploy/: the Kubernetes manifest's fields (no cluster is available to the
// tests: docs/farm.md), the Slurm scripts' directives, the container recipe's runtime stage. The Slurm
// scripts themselves run on a real one-node Slurm in scripts/test-slurm.sh (make test-slurm).

#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

std::string source(const std::string& path) {
    std::ifstream in(std::string(KEYRAY_SOURCE_DIR) + "/" + path);
    return {std::istreambuf_iterator<char>(in), {}};
}

TEST(Deploy, KubernetesIndexedJob) {
    const YAML::Node job = YAML::LoadFile(std::string(KEYRAY_SOURCE_DIR) + "/deploy/kubernetes/keyray-job.yaml");
    EXPECT_EQ(job["apiVersion"].as<std::string>(), "batch/v1");
    EXPECT_EQ(job["kind"].as<std::string>(), "Job");
    const YAML::Node spec = job["spec"];
    EXPECT_EQ(spec["completionMode"].as<std::string>(), "Indexed");
    EXPECT_GE(spec["completions"].as<int>(), 1);
    EXPECT_GE(spec["backoffLimitPerIndex"].as<int>(), 1);
    EXPECT_EQ(spec["template"]["spec"]["restartPolicy"].as<std::string>(), "Never");  // podFailurePolicy requires it

    // Exit codes 65 and 66 fail their index at once: a bad scene is not retried
    bool noRetryOnBadInput = false;
    for (const YAML::Node& rule : spec["podFailurePolicy"]["rules"]) {
        if (!rule["onExitCodes"]) continue;
        const YAML::Node codes = rule["onExitCodes"];
        std::vector<int> values = codes["values"].as<std::vector<int>>();
        if (rule["action"].as<std::string>() == "FailIndex" && codes["operator"].as<std::string>() == "In" &&
            codes["containerName"].as<std::string>() == "keyray" && values == std::vector<int>{65, 66})
            noRetryOnBadInput = true;
    }
    EXPECT_TRUE(noRetryOnBadInput);

    // The container renders the chunk of its completion index, with the same name the rule uses
    const YAML::Node container = spec["template"]["spec"]["containers"][0];
    EXPECT_EQ(container["name"].as<std::string>(), "keyray");
    const std::vector<std::string> args = container["args"].as<std::vector<std::string>>();
    ASSERT_FALSE(args.empty());
    EXPECT_EQ(args[0], "render");
    EXPECT_NE(std::find(args.begin(), args.end(), "--chunk-from-env"), args.end());
    const auto size = std::find(args.begin(), args.end(), "--chunk-size");
    ASSERT_NE(size, args.end());
    ASSERT_NE(size + 1, args.end());
    EXPECT_GE(std::stoi(*(size + 1)), 1);
}

TEST(Deploy, SlurmScriptsAskForRequeueTheWarningSignalAndTheEncodeDependency) {
    const std::string array = source("deploy/slurm/render-array.sbatch");
    for (const char* directive : {"#SBATCH --requeue\n", "#SBATCH --signal=USR1@120\n"}) EXPECT_NE(array.find(directive), std::string::npos) << directive;
    EXPECT_NE(array.find("--chunk-from-env"), std::string::npos);
    const std::string submit = source("deploy/slurm/submit.sh");
    for (const char* part : {"--array=0-", "--dependency=afterok:", "--dependency=afternotok:", "--kill-on-invalid-dep=yes"})
        EXPECT_NE(submit.find(part), std::string::npos) << part;
}

TEST(Deploy, ContainerRuntimeStageHasNoBuildPackages) {
    const std::string dockerfile = source("deploy/docker/Dockerfile");
    const std::size_t runtime = dockerfile.rfind("FROM debian:12");
    ASSERT_NE(runtime, std::string::npos);
    ASSERT_NE(dockerfile.find("FROM debian:12 AS build"), std::string::npos);
    const std::string stage = dockerfile.substr(runtime);
    EXPECT_EQ(stage.find("-dev"), std::string::npos) << stage;
    EXPECT_EQ(stage.find("build-essential"), std::string::npos);
    EXPECT_NE(stage.find("COPY --from=build"), std::string::npos);
}

}  // namespace
