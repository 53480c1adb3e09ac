// tools/run/cluster: the files cannot run here, so check what can be: the Kubernetes YAML
// parses and is wired up (Indexed Job, JOB_COMPLETION_INDEX -> --shard, completions = SHARDS,
// the claim it mounts exists, the merge waits for the shards), every `tools/sag batch` flag in
// both files is one the runner accepts, and the Slurm script's dry run gives the right shard
// and merge commands.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "benchmark_batch.hpp"

namespace quadsag::run {
namespace {

namespace fs = std::filesystem;

const std::string kDir = QUADSAG_SOURCE_DIR "/tools/run/cluster";

std::string ReadText(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The flags after each "tools/sag batch" in a text, up to the end of its line (lines ending
// in a backslash continue).
std::set<std::string> BatchFlags(const std::string& text) {
  std::set<std::string> flags;
  const std::regex flag("(^|\\s)(--[a-z-]+)");
  for (std::size_t at = text.find("tools/sag batch"); at != std::string::npos;
       at = text.find("tools/sag batch", at + 1)) {
    std::size_t end = text.find('\n', at);
    while (end != std::string::npos && end > 0 && text[end - 1] == '\\')
      end = text.find('\n', end + 1);
    const std::string cmd = text.substr(at, end == std::string::npos ? end : end - at);
    for (std::sregex_iterator it(cmd.begin(), cmd.end(), flag), last; it != last; ++it)
      flags.insert((*it)[2]);
  }
  return flags;
}

void ExpectKnownFlags(const std::set<std::string>& flags, const std::string& file) {
  const std::string usage = kBenchmarkUsage;
  EXPECT_FALSE(flags.empty()) << file;
  for (const auto& f : flags)
    EXPECT_NE(usage.find(f + " "), std::string::npos)
        << file << " uses " << f << ", which `batch` does not take";
}

TEST(ClusterFiles, TheIndexedJobParsesAndIsWiredUp) {
  const std::string file = kDir + "/batch-indexed-job.yaml";
  std::vector<YAML::Node> docs;
  ASSERT_NO_THROW(docs = YAML::LoadAllFromFile(file));
  ASSERT_EQ(docs.size(), 3u);
  std::string claim;
  const YAML::Node* shards = nullptr;
  const YAML::Node* merge = nullptr;
  for (const auto& d : docs) {
    const std::string kind = d["kind"].as<std::string>();
    if (kind == "PersistentVolumeClaim") {
      claim = d["metadata"]["name"].as<std::string>();
      EXPECT_EQ(d["spec"]["accessModes"][0].as<std::string>(), "ReadWriteMany");
    } else if (kind == "Job" && d["spec"]["completionMode"]) {
      shards = &d;
    } else if (kind == "Job") {
      merge = &d;
    }
  }
  ASSERT_FALSE(claim.empty());
  ASSERT_TRUE(shards && merge);
  const YAML::Node job = (*shards)["spec"];
  EXPECT_EQ(job["completionMode"].as<std::string>(), "Indexed");
  auto env_of = [](const YAML::Node& container) {
    std::map<std::string, std::string> env;
    for (const auto& e : container["env"])
      env[e["name"].as<std::string>()] = e["value"].as<std::string>();
    return env;
  };
  for (const YAML::Node* j : {shards, merge}) {
    const YAML::Node pod = (*j)["spec"]["template"]["spec"];
    EXPECT_EQ(pod["restartPolicy"].as<std::string>(), "Never");
    EXPECT_EQ(pod["volumes"][0]["persistentVolumeClaim"]["claimName"].as<std::string>(), claim);
    const YAML::Node c = pod["containers"][0];
    EXPECT_EQ(c["volumeMounts"][0]["mountPath"].as<std::string>(), "/shared");
    EXPECT_EQ(c["workingDir"].as<std::string>(), "/opt/quadsag");  // the Dockerfile's WORKDIR
    const auto env = env_of(c);
    EXPECT_EQ(env.at("SHARDS"), job["completions"].as<std::string>());
  }
  const YAML::Node c = job["template"]["spec"]["containers"][0];
  const std::string cmd = c["args"][0].as<std::string>();
  EXPECT_NE(cmd.find("tools/sag batch --benchmark"), std::string::npos) << cmd;
  EXPECT_NE(cmd.find("--shard \"$((JOB_COMPLETION_INDEX + 1))/$SHARDS\""), std::string::npos)
      << cmd;
  EXPECT_NE(cmd.find("--out \"/shared/$BATCH/shard-$((JOB_COMPLETION_INDEX + 1))\""),
            std::string::npos)
      << cmd;
  EXPECT_EQ(job["parallelism"].as<int>(), job["completions"].as<int>());
  const std::string merge_cmd =
      (*merge)["spec"]["template"]["spec"]["containers"][0]["args"][0].as<std::string>();
  EXPECT_NE(merge_cmd.find("shard-*/batch.json"), std::string::npos) << merge_cmd;
  EXPECT_NE(merge_cmd.find("tools/sag batch --merge /shared/$BATCH/shard-*"), std::string::npos)
      << merge_cmd;
  ExpectKnownFlags(BatchFlags(cmd + "\n" + merge_cmd + "\n"), file);
}

std::string DryRun(const std::string& env) {
  const fs::path out =
      fs::temp_directory_path() / ("cluster_files_test_" + std::to_string(getpid()));
  const std::string cmd = "env -i PATH=/usr/bin:/bin OUT='" + out.string() +
                          "' DRY_RUN=1 CONTAINER=apptainer IMAGE=q.sif " + env + " bash '" + kDir +
                          "/slurm_batch.sbatch' 2>&1";
  std::string text;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof(buf), p)) text += buf;
    pclose(p);
  }
  fs::remove_all(out);
  // The folder name varies with the pid: show it as OUT.
  for (std::size_t at; (at = text.find(out.string())) != std::string::npos;)
    text.replace(at, out.string().size(), "OUT");
  return text;
}

TEST(ClusterFiles, TheSlurmScriptRunsTheShardOfItsTaskAndTheMerge) {
  const std::string file = kDir + "/slurm_batch.sbatch";
  const std::string text = ReadText(file);
  EXPECT_NE(text.find("--shard \"$K/$N\""), std::string::npos);
  EXPECT_NE(text.find("K=$((SLURM_ARRAY_TASK_ID + 1))"), std::string::npos);
  ExpectKnownFlags(BatchFlags(text), file);
  EXPECT_EQ(DryRun("SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=4 COUNT=40 SEED=5"),
            "apptainer exec --bind OUT:OUT --pwd /opt/quadsag q.sif tools/sag batch --benchmark "
            "configs/benchmarks/sag.yaml --count 40 --seed 5 --jobs 1 --keep failed --shard 3/4 "
            "--out OUT/shard-3 \n");
  EXPECT_NE(DryRun("").find("submit as an array job"), std::string::npos);
  EXPECT_NE(DryRun("MERGE=1").find("no OUT/shard-* to merge"), std::string::npos);
}

}  // namespace
}  // namespace quadsag::run
