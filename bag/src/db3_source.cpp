// SPDX-License-Identifier: MIT
// BagSource for rosbag2's SQLite storage (.db3, the default before ROS 2 Iron), through
// libsqlite3. Only the columns every schema has are read: topics(id, name, type,
// serialization_format) and messages(id, topic_id, timestamp, data); the other tables
// (schema, metadata, message_definitions) and columns (offered_qos_profiles,
// type_description_hash) differ from Foxy to Jazzy and are not needed. Messages are read in
// timestamp order (ties by row id), as `ros2 bag play` does.
#include <sqlite3.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "bag_source.h"
#include "cdr.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

/// The file's size against the page count and page size its header declares (SQLite file
/// format, section 1.3: page size at byte 16, in-header page count at byte 28, valid when the
/// change counter at 24 equals the one at 92). A truncated file fails here, by name, rather
/// than as "database disk image is malformed" halfway through the messages.
void CheckHeader(const std::string& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw Error(file + ": cannot be opened");
  const auto size = static_cast<std::uint64_t>(in.tellg());
  unsigned char h[100] = {};
  in.seekg(0);
  in.read(reinterpret_cast<char*>(h), sizeof h);
  if (in.gcount() != sizeof h || std::memcmp(h, "SQLite format 3", 16) != 0) {
    throw Error(file + ": byte offset 0: not an SQLite database (" + std::to_string(size) +
                " bytes, no complete 100-byte SQLite header)");
  }
  auto be32 = [&](int at) {
    return (std::uint32_t{h[at]} << 24) | (std::uint32_t{h[at + 1]} << 16) |
           (std::uint32_t{h[at + 2]} << 8) | std::uint32_t{h[at + 3]};
  };
  std::uint64_t page = (std::uint32_t{h[16]} << 8) | h[17];
  if (page == 1) page = 65536;
  const std::uint64_t pages = be32(28);
  if (pages != 0 && be32(24) == be32(92) && page * pages > size) {
    throw Error(file + ": byte offset " + std::to_string(size) +
                ": SQLite database is truncated: its header declares " + std::to_string(pages) +
                " pages of " + std::to_string(page) + " bytes (" + std::to_string(page * pages) +
                " bytes) but the file has " + std::to_string(size));
  }
}

class Statement {
 public:
  Statement(sqlite3* db, const std::string& file, const std::string& sql) : file_(file) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      const std::string why = sqlite3_errmsg(db);
      throw Error(file + ": not a rosbag2 database: " + why + " (in: " + sql + ")");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// The next row; false at the end. Throws Error naming the file on a read error.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw Error(file_ + ": SQLite: " + sqlite3_errmsg(sqlite3_db_handle(stmt_)));
  }
  std::int64_t Int(int column) const { return sqlite3_column_int64(stmt_, column); }
  int Type(int column) const { return sqlite3_column_type(stmt_, column); }
  std::string Text(int column) const {
    const unsigned char* t = sqlite3_column_text(stmt_, column);
    return t == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(t));
  }
  std::string_view Blob(int column) const {
    const void* p = sqlite3_column_blob(stmt_, column);
    const int n = sqlite3_column_bytes(stmt_, column);
    return p == nullptr ? std::string_view() : std::string_view(static_cast<const char*>(p), n);
  }

 private:
  const std::string& file_;
  sqlite3_stmt* stmt_ = nullptr;
};

struct Db3Topic {
  std::string name, type, serialization;
};

/// A message row as read: its topic, and its payload (valid until the next Step()).
struct Db3Row {
  std::int64_t id = 0;
  const Db3Topic* topic = nullptr;
  std::string_view data;
};

class Db3Source final : public BagSource {
 public:
  Db3Source(std::string path, std::string file) : path_(std::move(path)), file_(std::move(file)) {
    CheckHeader(file_);
    if (sqlite3_open_v2(file_.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw Error(file_ + ": cannot be opened as an SQLite database: " + why);
    }
    try {
      NeedTables();
      ReadTopics();
    } catch (...) {
      sqlite3_close(db_);
      throw;
    }
  }
  ~Db3Source() override {
    scans_.reset();
    sqlite3_close(db_);
  }

  const std::string& path() const override { return path_; }
  const std::vector<TopicInfo>& topics() const override { return topics_; }

  void ReadPoses(const std::string& odom_topic, std::vector<TransformMessage>& tf,
                 std::vector<OdometryMessage>& odom) override {
    std::vector<std::int64_t> ids;
    for (const auto& [id, t] : by_id_) {
      const std::string type = ShortRos2Type(t.type);
      if ((type == kTfType && (t.name == "/tf" || t.name == "/tf_static")) ||
          (type == kOdometryType && !odom_topic.empty() && t.name == odom_topic)) {
        ids.push_back(id);
      }
    }
    if (ids.empty()) return;
    Statement s(db_, file_, MessagesOf(ids));
    Db3Row row;
    while (NextRow(s, row)) {
      const CdrSource where{file_, static_cast<std::uint64_t>(row.id), row.topic->name, "row id"};
      if (ShortRos2Type(row.topic->type) == kTfType) {
        DecodeTfMessage(row.data, where, row.topic->name == "/tf_static", tf);
      } else {
        odom.push_back(DecodeOdometry(row.data, where));
      }
    }
  }

  void StartScans(const std::string& topic) override {
    std::vector<std::int64_t> ids;
    for (const auto& [id, t] : by_id_) {
      if (t.name == topic) ids.push_back(id);
    }
    scans_.reset();
    scans_ = std::make_unique<Statement>(db_, file_, MessagesOf(ids));
  }

  bool NextScan(ScanMessage& scan) override {
    Db3Row row;
    if (!scans_ || !NextRow(*scans_, row)) return false;
    scan = DecodeLaserScan(row.data,
                           {file_, static_cast<std::uint64_t>(row.id), row.topic->name, "row id"});
    return true;
  }

 private:
  void NeedTables() {
    std::set<std::string> tables;
    Statement s(db_, file_, "SELECT name FROM sqlite_master WHERE type = 'table'");
    while (s.Step()) tables.insert(s.Text(0));
    for (const char* need : {"topics", "messages"}) {
      if (tables.count(need) != 0) continue;
      std::string have;
      for (const std::string& t : tables) have += (have.empty() ? "" : ", ") + t;
      throw Error(file_ + ": not a rosbag2 database: no '" + need +
                  "' table (tables: " + (have.empty() ? "none" : have) + ")");
    }
  }

  void ReadTopics() {
    Statement t(db_, file_, "SELECT id, name, type, serialization_format FROM topics");
    while (t.Step()) by_id_[t.Int(0)] = {t.Text(1), t.Text(2), t.Text(3)};
    std::map<std::int64_t, TopicInfo> info;
    Statement m(db_, file_,
                "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp), MIN(id) FROM messages "
                "GROUP BY topic_id");
    while (m.Step()) {
      const auto it = by_id_.find(m.Int(0));
      if (it == by_id_.end()) {
        throw Error(file_ + ": row id " + std::to_string(m.Int(4)) + ": message on topic id " +
                    std::to_string(m.Int(0)) + ", which the topics table does not define (" +
                    std::to_string(m.Int(1)) + " such messages)");
      }
      info[m.Int(0)] = {it->second.name, ShortRos2Type(it->second.type),
                        static_cast<std::size_t>(m.Int(1)), static_cast<double>(m.Int(2)) * 1e-9,
                        static_cast<double>(m.Int(3)) * 1e-9};
    }
    for (const auto& [id, t] : by_id_) {
      const auto it = info.find(id);
      topics_.push_back(it != info.end() ? it->second
                                         : TopicInfo{t.name, ShortRos2Type(t.type), 0, 0.0, 0.0});
    }
  }

  static std::string MessagesOf(const std::vector<std::int64_t>& topic_ids) {
    std::string in;
    for (const std::int64_t id : topic_ids) in += (in.empty() ? "" : ", ") + std::to_string(id);
    return "SELECT id, topic_id, data FROM messages WHERE topic_id IN (" + in +
           ") ORDER BY timestamp, id";
  }

  /// The next row of a MessagesOf() statement, its payload checked to be CDR bytes.
  bool NextRow(Statement& s, Db3Row& row) const {
    if (!s.Step()) return false;
    row.id = s.Int(0);
    const auto it = by_id_.find(s.Int(1));
    if (it == by_id_.end())
      throw Error(file_ + ": row id " + std::to_string(row.id) + ": no topic");
    row.topic = &it->second;
    if (row.topic->serialization != "cdr") {
      throw Error(file_ + ": row id " + std::to_string(row.id) + ": topic " + row.topic->name +
                  " is serialized as '" + row.topic->serialization +
                  "'; slam2d reads ROS 2 CDR messages only");
    }
    if (s.Type(2) != SQLITE_BLOB) {
      throw Error(file_ + ": row id " + std::to_string(row.id) + ": " + row.topic->name +
                  " message: data is not a BLOB");
    }
    row.data = s.Blob(2);
    return true;
  }

  std::string path_, file_;
  sqlite3* db_ = nullptr;
  std::map<std::int64_t, Db3Topic> by_id_;
  std::vector<TopicInfo> topics_;
  std::unique_ptr<Statement> scans_;
};

}  // namespace

std::unique_ptr<BagSource> OpenDb3File(const std::string& path, const std::string& file) {
  return std::make_unique<Db3Source>(path, file);
}

}  // namespace slam2d::bag
