// Output files: CSV and JSON, written atomically (a temporary file, then rename), so that a killed program
// never leaves a half-written file behind.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stigmergy/experiment.hpp"

namespace stigmergy {

// Every parameter of a scenario (and its network), as run.json echoes it.
nlohmann::ordered_json to_json(const Scenario& s);
nlohmann::ordered_json to_json(const Network& n);

std::string minutes_csv(const std::vector<MinuteRecord>& minutes);

// pucks.csv rows for one record: minute,puck,x_m,y_m,held_by.
void append_pucks_csv(std::string& out, const World& w, int minute);
inline constexpr const char* kPucksCsvHeader = "minute,puck,x_m,y_m,held_by\n";

// Creates the directory if needed; throws InputError naming `option` when it cannot be made or written. True
// when it was created here.
bool prepare_output_dir(const std::string& dir, const char* option = "--out");

// Writes all of `bytes` to `fd` (retrying short writes and EINTR), then fsyncs it; 0, or the errno of the
// failure (ENOSPC for a write that makes no progress).
int write_durably(int fd, const std::string& bytes);

// Writes `content` to `path` through `path.tmp`, fsync and a rename; a failed write (a full disk) removes
// the temporary file, leaves `path` as it was, and throws InputError naming the file and the system's reason.
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace stigmergy
