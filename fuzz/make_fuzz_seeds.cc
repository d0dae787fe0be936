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
    recording.env.kind = rilo::env::ParseGridKind(env);
    recording.episodes = 3;
    recording.out = (dir / (std::string(env) + ".tfrecord")).string();
    recording.overwrite = true;
    rilo::expert::RecordPlannerDemos(recording);
  }
  std::string framed;
  for (const char* payload : {"", "a", "hello rilo"}) rilo::AppendFramedRecord(payload, &framed);
  rilo::WriteStringToFile((dir / "framing.tfrecord").string(), framed);
  return 0;
}
