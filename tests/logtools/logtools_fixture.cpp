// The publisher and checker of the log-tools integration test. `publish` sends a known sequence
// of ROBOT_STATE, DETECTIONS and HEARTBEAT messages (plus undecodable ones); `check-csv` verifies
// what `quadsag_log export --csv` made of it, value by value, from the same generator.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "quadsag/detections_t.hpp"
#include "quadsag/heartbeat_t.hpp"
#include "quadsag/robot_state_t.hpp"

namespace {

constexpr int kRobotStates = 400;  // at 200 Hz: 2 s
constexpr int kDetectionsEvery = 10;
constexpr int kHeartbeatEvery = 40;
constexpr int kGarbage = 5;
constexpr int kTruncated = 3;

quadsag::robot_state_t MakeRobotState(int i) {
  quadsag::robot_state_t m{};
  m.utime = int64_t{i} * 5000;
  m.p_WB[0] = i * 0.001;
  m.quat_WB[0] = 1.0;
  m.arm_q[6] = -0.5 * i;
  m.foot_contact[0] = i % 2;
  m.leg_mode = static_cast<int8_t>(i % 3);
  return m;
}

quadsag::detections_t MakeDetections(int k) {
  quadsag::detections_t m{};
  m.utime = int64_t{k} * 50000;
  m.frame_id = k;
  m.target_class = "mug";
  m.num_detections = k % 4;  // 0..3: the CSV header is the union
  for (int d = 0; d < m.num_detections; ++d) {
    quadsag::detection_t det{};
    det.class_name = "obj," + std::to_string(d);  // needs CSV quoting
    det.class_id = d;
    det.confidence = 0.5f + 0.125f * static_cast<float>(d);
    for (int j = 0; j < 4; ++j) det.box[j] = k * 10 + d + j * 0.25;
    m.detections.push_back(det);
  }
  m.has_target = m.num_detections > 0;
  return m;
}

quadsag::heartbeat_t MakeHeartbeat(int k) {
  quadsag::heartbeat_t m{};
  m.utime = int64_t{k} * 200000;
  m.process = "test_publisher";
  m.host = "testhost";
  m.pid = 4242;
  m.state = quadsag::heartbeat_t::RUNNING;
  m.detail = "";
  m.ticks = k;
  m.period_mean_us = 5000;
  m.period_max_us = 5100;
  m.compute_mean_us = 12;
  m.compute_p99_us = 30;
  m.compute_max_us = 45;
  m.num_counters = 1;
  m.counter_names = {"ROBOT_STATE.dropped"};
  m.counter_values = {k};
  return m;
}

int Publish() {
  lcm::LCM lcm;
  if (!lcm.good()) {
    std::fprintf(stderr, "publisher: LCM failed to start\n");
    return 1;
  }
  auto next = std::chrono::steady_clock::now();
  int published[3] = {0, 0, 0};
  for (int i = 0; i < kRobotStates; ++i) {
    const quadsag::robot_state_t state = MakeRobotState(i);
    lcm.publish("ROBOT_STATE", &state);
    ++published[0];
    if (i % kDetectionsEvery == 0) {
      const quadsag::detections_t detections = MakeDetections(i / kDetectionsEvery);
      lcm.publish("DETECTIONS", &detections);
      ++published[1];
    }
    if (i % kHeartbeatEvery == 0) {
      const quadsag::heartbeat_t heartbeat = MakeHeartbeat(i / kHeartbeatEvery);
      lcm.publish("HEARTBEAT", &heartbeat);
      ++published[2];
    }
    if (i < kGarbage) {
      const char garbage[] = "not an LCM message at all";
      lcm.publish("GARBAGE", garbage, sizeof(garbage));
    }
    if (i < kTruncated) {
      std::vector<uint8_t> bytes(static_cast<size_t>(state.getEncodedSize()));
      state.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
      lcm.publish("ROBOT_STATE_CUT", bytes.data(), static_cast<unsigned>(bytes.size() / 2));
    }
    next += std::chrono::microseconds(5000);
    std::this_thread::sleep_until(next);
  }
  std::printf("published ROBOT_STATE=%d DETECTIONS=%d HEARTBEAT=%d\n", published[0], published[1],
              published[2]);
  return 0;
}

// RFC 4180 reader: quoted cells may hold commas, quotes and newlines.
bool ReadCsvRow(std::istream& in, std::vector<std::string>* row) {
  row->clear();
  std::string cell;
  bool quoted = false;
  bool any = false;
  char c;
  while (in.get(c)) {
    any = true;
    if (quoted) {
      if (c == '"') {
        if (in.peek() == '"') {
          cell += '"';
          in.get();
        } else {
          quoted = false;
        }
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row->push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      row->push_back(cell);
      return true;
    } else {
      cell += c;
    }
  }
  if (any) row->push_back(cell);
  return any;
}

class Checker {
 public:
  explicit Checker(std::vector<std::string> header) : header_(std::move(header)) {
    for (size_t i = 0; i < header_.size(); ++i) index_[header_[i]] = i;
  }
  bool Has(const std::string& column) const { return index_.count(column) > 0; }
  void ExpectColumn(const std::string& column, bool present) {
    if (Has(column) != present) Fail("column '" + column + (present ? "' missing" : "' present"));
  }
  void ExpectNumber(const std::vector<std::string>& row, const std::string& column, double expected,
                    int row_number) {
    const std::string* cell = Cell(row, column, row_number);
    if (cell == nullptr) return;
    char* end = nullptr;
    const double value = std::strtod(cell->c_str(), &end);
    if (cell->empty() || *end != '\0' || value != expected) {
      Fail("row " + std::to_string(row_number) + " " + column + " = '" + *cell + "', expected " +
           std::to_string(expected));
    }
  }
  void ExpectText(const std::vector<std::string>& row, const std::string& column,
                  const std::string& expected, int row_number) {
    const std::string* cell = Cell(row, column, row_number);
    if (cell != nullptr && *cell != expected) {
      Fail("row " + std::to_string(row_number) + " " + column + " = '" + *cell + "', expected '" +
           expected + "'");
    }
  }
  void Fail(const std::string& message) {
    if (++failures_ <= 20) std::fprintf(stderr, "check-csv: %s\n", message.c_str());
  }
  int failures() const { return failures_; }

 private:
  const std::string* Cell(const std::vector<std::string>& row, const std::string& column,
                          int row_number) {
    const auto found = index_.find(column);
    if (found == index_.end()) {
      Fail("no column '" + column + "'");
      return nullptr;
    }
    if (row.size() != header_.size()) {
      Fail("row " + std::to_string(row_number) + " has " + std::to_string(row.size()) +
           " cells, header " + std::to_string(header_.size()));
      return nullptr;
    }
    return &row[found->second];
  }

  std::vector<std::string> header_;
  std::map<std::string, size_t> index_;
  int failures_ = 0;
};

int CheckCsv(const std::string& channel, const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> header;
  if (!in || !ReadCsvRow(in, &header)) {
    std::fprintf(stderr, "check-csv: cannot read %s\n", path.c_str());
    return 1;
  }
  Checker check(header);
  check.ExpectColumn("log_utime", true);
  check.ExpectColumn("channel", true);
  if (header.size() < 2 || header[0] != "log_utime" || header[1] != "channel") {
    check.Fail("log_utime and channel must be the first columns");
  }
  std::vector<std::string> row;
  int rows = 0;
  int expected_rows = 0;
  if (channel == "ROBOT_STATE") {
    expected_rows = kRobotStates;
    check.ExpectColumn("leg_tau[11]", true);
    check.ExpectColumn("leg_tau[12]", false);
    while (ReadCsvRow(in, &row)) {
      const quadsag::robot_state_t m = MakeRobotState(rows);
      check.ExpectText(row, "channel", "ROBOT_STATE", rows);
      check.ExpectNumber(row, "utime", static_cast<double>(m.utime), rows);
      check.ExpectNumber(row, "p_WB[0]", m.p_WB[0], rows);
      check.ExpectNumber(row, "quat_WB[0]", 1.0, rows);
      check.ExpectNumber(row, "arm_q[6]", m.arm_q[6], rows);
      check.ExpectNumber(row, "foot_contact[0]", m.foot_contact[0], rows);
      check.ExpectNumber(row, "leg_mode", m.leg_mode, rows);
      ++rows;
    }
  } else if (channel == "DETECTIONS") {
    expected_rows = kRobotStates / kDetectionsEvery;
    check.ExpectColumn("detections[2].box[3]", true);
    check.ExpectColumn("detections[3].box[0]", false);
    while (ReadCsvRow(in, &row)) {
      const quadsag::detections_t m = MakeDetections(rows);
      check.ExpectNumber(row, "utime", static_cast<double>(m.utime), rows);
      check.ExpectNumber(row, "num_detections", m.num_detections, rows);
      check.ExpectText(row, "target_class", "mug", rows);
      for (int d = 0; d < 3; ++d) {
        const std::string prefix = "detections[" + std::to_string(d) + "].";
        if (d < m.num_detections) {
          check.ExpectText(row, prefix + "class_name", m.detections[d].class_name, rows);
          check.ExpectNumber(row, prefix + "confidence", m.detections[d].confidence, rows);
          for (int j = 0; j < 4; ++j) {
            check.ExpectNumber(row, prefix + "box[" + std::to_string(j) + "]",
                               m.detections[d].box[j], rows);
          }
        } else {
          check.ExpectText(row, prefix + "box[0]", "", rows);
          check.ExpectText(row, prefix + "class_name", "", rows);
        }
      }
      ++rows;
    }
  } else {
    std::fprintf(stderr, "check-csv: no expectations for channel %s\n", channel.c_str());
    return 1;
  }
  if (rows != expected_rows) {
    check.Fail(std::to_string(rows) + " rows, expected " + std::to_string(expected_rows));
  }
  std::printf("check-csv %s: %d rows, %zu columns, %d failures\n", channel.c_str(), rows,
              header.size(), check.failures());
  return check.failures() == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "publish" && argc == 2) return Publish();
  if (command == "check-csv" && argc == 4) return CheckCsv(argv[2], argv[3]);
  std::fprintf(stderr, "usage: logtools_fixture publish | check-csv CHANNEL FILE\n");
  return 2;
}
