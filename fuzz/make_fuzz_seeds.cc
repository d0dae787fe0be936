// Writes a seed corpus for record_reader_fuzz: small valid logs, so the fuzzer starts from
// inputs whose checksums are right and mutates from there.
// usage: make_fuzz_seeds DIR
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/file_util.h"
#include "common/record_io.h"
#include "expert/demo_recorder.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  for (const auto* env : {"grid-f", "grid-p"}) {
    rilo::expert::DemoRecording recording;
    rilo::env::GridConfig grid;
    grid.kind = rilo::env::ParseGridKind(env);
    recording.env = grid;
    recording.episodes = 3;
    recording.out = (dir / (std::string(env) + ".tfrecord")).string();
    recording.overwrite = true;
    rilo::expert::RecordPlannerDemos(recording);
  }
  // doom-myway's poses, for the reader's checks of them.
  rilo::expert::DemoRecording doom;
  rilo::env::doom::DoomConfig config;
  config.spawn = rilo::env::doom::SpawnRule::kDense;
  config.timeout_tics = 120;  // short episodes: a small seed
  doom.env = config;
  doom.episodes = 2;
  doom.out = (dir / "doom-myway.tfrecord").string();
  doom.overwrite = true;
  rilo::expert::RecordGeodesicDemos(doom);
  std::string framed;
  for (const char* payload : {"", "a", "hello rilo"}) rilo::AppendFramedRecord(payload, &framed);
  rilo::WriteStringToFile((dir / "framing.tfrecord").string(), framed);
  return 0;
}
