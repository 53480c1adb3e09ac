// Issue 17: one hostile DETECTIONS or CAMERA event in a log made `video` and `plot` produce
// nothing (the generated decoder threw out of the log reader). The viz log reader on a real
// lcm-logger format file with such events: they are counted decode errors, the rest is read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <vector>

#include "quadsag/bus/malformed.hpp"
#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/viz/run_log.hpp"

namespace quadsag::hostile {
namespace {

void Write(lcm::LogFile* log, const std::string& channel, std::vector<uint8_t> bytes) {
  lcm::LogEvent e;
  e.timestamp = 0;
  e.channel = channel;
  e.datalen = static_cast<int32_t>(bytes.size());
  e.data = bytes.data();
  ASSERT_EQ(log->writeEvent(&e), 0);
}

TEST(HostileLog, BadEventsAreCountedAndTheRestOfTheLogIsRead) {
  char path[] = "/tmp/quadsag-hostile-log-XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  close(fd);
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    for (int i = 1; i <= 10; ++i) {
      Write(&log, "ROBOT_STATE", Encode(bus::samples::RobotState(i)));
      if (i == 5) {
        // 20,000,000 detections claimed; a negative string length in a camera frame.
        auto det = Encode(bus::samples::Detections(i));
        PutBigEndian(det, 32 + 4 + bus::samples::Detections(i).target_class.size() + 1, 20000000,
                     4);
        Write(&log, "DETECTIONS", det);
        auto cam = Encode(bus::samples::CameraFrame(4, 3, i));
        // color_size: after fingerprint, utime, frame_id, intrinsics (40 bytes), color_encoding
        PutBigEndian(cam, 8 + 8 + 8 + 40 + 1, static_cast<uint32_t>(-7), 4);
        Write(&log, "CAMERA", cam);
      }
      Write(&log, "DETECTIONS", Encode(bus::samples::Detections(i)));
    }
  }
  viz::RunLog run;
  std::string error;
  ASSERT_TRUE(viz::LoadRunLog(path, &run, &error)) << error;
  EXPECT_EQ(run.robot.size(), 10u);
  EXPECT_EQ(run.detections.size(), 10u);
  EXPECT_EQ(run.channels["DETECTIONS"].decode_errors, 1);
  EXPECT_EQ(run.channels["CAMERA"].decode_errors, 1);
  EXPECT_NE(run.Warnings(), "");
  std::printf("warnings: %s\n", run.Warnings().c_str());
  std::remove(path);
}

}  // namespace
}  // namespace quadsag::hostile
