// The operation log's write-behind rows (record_operation: dry-run plans): seen by the next read,
// written at a clean close, written by the caller when the queue is full, in order, and a row the
// writer thread cannot store is counted without harming the stored data or the process.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "spg/core/error.hpp"
#include "spg/storage/storage.hpp"
#include "spg/test/temp_dir.hpp"

namespace spg::storage {
namespace {

class OplogDb : public ::testing::Test {
 protected:
  std::string path() const { return (dir_ / "spgd.db").string(); }

  /// Rows of the operations table as another connection sees them (what is committed).
  std::int64_t committed_rows() const {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open_v2(path().c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM operations", -1, &st, nullptr),
              SQLITE_OK);
    EXPECT_EQ(sqlite3_step(st), SQLITE_ROW);
    const std::int64_t n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    sqlite3_close(db);
    return n;
  }

  spg::test::TempDir dir_{"spg-oplog"};
};

/// A dry run's row as the controller records it.
std::string dry_run(Storage& s, const std::string& result = "") {
  const std::string id = s.reserve_operation();
  s.record_operation(id, "Grasp", 1000, "OK", "", "", result);
  return id;
}

StorageOptions no_writer(std::size_t capacity = 4096) {
  StorageOptions o;
  o.operation_queue_capacity = capacity;
  o.operation_writer = false;
  return o;
}

TEST_F(OplogDb, ADryRunIsSeenByTheNextRead) {
  Storage s(path());  // the writer thread, gathering for its default time
  const std::string id = dry_run(s, "profile-3");
  const auto ops = s.list_operations({}).items;
  ASSERT_EQ(ops.size(), 1u);
  EXPECT_EQ(ops[0].id, id);
  EXPECT_EQ(ops[0].name, "Grasp");
  EXPECT_EQ(ops[0].start_unix_ms, 1000);
  EXPECT_TRUE(ops[0].end_unix_ms.has_value());
  EXPECT_EQ(ops[0].status_code, "OK");
  EXPECT_EQ(ops[0].result_id, "profile-3");
  EXPECT_EQ(s.operation_write_failures(), 0u);
}

TEST_F(OplogDb, QueuedRowsAreWrittenByAReadWithoutAWriter) {
  Storage s(path(), no_writer());
  const std::string a = dry_run(s), b = dry_run(s);
  EXPECT_EQ(committed_rows(), 0);  // still queued: nothing else writes them
  const auto ops = s.list_operations({}).items;
  ASSERT_EQ(ops.size(), 2u);
  EXPECT_EQ(ops[0].id, b);
  EXPECT_EQ(ops[1].id, a);
  EXPECT_EQ(committed_rows(), 2);
}

TEST_F(OplogDb, QueuedRowsSurviveACleanClose) {
  std::vector<std::string> ids;
  {
    Storage s(path(), no_writer());
    for (int i = 0; i < 5; ++i) ids.push_back(dry_run(s));
    EXPECT_EQ(committed_rows(), 0);
  }
  {
    StorageOptions slow;  // the writer would wait an hour: the close must not
    slow.operation_gather = std::chrono::hours(1);
    Storage s(path(), slow);
    for (int i = 0; i < 5; ++i) ids.push_back(dry_run(s));
  }
  Storage s(path());
  const auto ops = s.list_operations({}).items;
  ASSERT_EQ(ops.size(), ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ops[ids.size() - 1 - i].id, ids[i]);
  EXPECT_EQ(s.close_interrupted_operations(), 0);  // every row is complete
}

TEST_F(OplogDb, FlushWritesEverythingQueued) {
  Storage s(path(), no_writer());
  dry_run(s);
  dry_run(s);
  s.flush_operations();
  EXPECT_EQ(committed_rows(), 2);
}

TEST_F(OplogDb, AFullQueueIsWrittenOnTheCallersThread) {
  Storage s(path(), no_writer(3));
  for (int i = 0; i < 3; ++i) dry_run(s);
  EXPECT_EQ(committed_rows(), 0);  // three queued
  const std::string fourth = dry_run(s);
  EXPECT_EQ(committed_rows(), 4);  // full: the three and the fourth, at once
  dry_run(s);
  EXPECT_EQ(committed_rows(), 4);  // queued again
  const auto ops = s.list_operations({}).items;
  ASSERT_EQ(ops.size(), 5u);
  EXPECT_EQ(ops[1].id, fourth);
  EXPECT_EQ(committed_rows(), 5);
}

// Threads mixing dry runs (queued, a small queue so that callers also write) with operations
// that are begun and finished at once: every row lands, once, under its id, complete, and the
// listing is in id order with no gap.
TEST_F(OplogDb, RowsKeepTheirIdsAndOrderUnderConcurrentCalls) {
  StorageOptions small;
  small.operation_queue_capacity = 4;
  small.operation_gather = std::chrono::milliseconds(1);
  Storage s(path(), small);
  std::mutex mutex;
  std::map<std::string, std::string> expected;  // id -> name + status
  constexpr int kThreads = 4, kCalls = 60;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kCalls; ++i) {
        std::string id, what;
        if (i % 3 == 2) {
          id = s.begin_operation("Release");
          s.finish_operation(id, "OK", "", "", "");
          what = "Release OK";
        } else {
          id = s.reserve_operation();
          const std::string status = i % 2 ? "OK" : "INVALID_ARGUMENT";
          s.record_operation(id, "Grasp", 1000 + t, status, "", "", "");
          what = "Grasp " + status;
        }
        std::lock_guard<std::mutex> lock(mutex);
        EXPECT_TRUE(expected.emplace(id, what).second) << id << " handed out twice";
      }
    });
  }
  for (auto& th : threads) th.join();
  const auto ops = s.list_operations({kMaxPageSize, ""}).items;
  ASSERT_EQ(ops.size(), expected.size());
  for (std::size_t i = 0; i < ops.size(); ++i) {
    EXPECT_EQ(ops[i].id, "op-" + std::to_string(ops.size() - i));  // newest first, no gap
    EXPECT_EQ(ops[i].name + " " + ops[i].status_code, expected.at(ops[i].id));
    EXPECT_TRUE(ops[i].end_unix_ms.has_value());
  }
  EXPECT_EQ(s.operation_write_failures(), 0u);
}

// A row the writer thread cannot insert (here: its id is already taken) is logged and counted;
// the stored row stays as it was, the rows around it are stored, and the storage goes on.
TEST_F(OplogDb, AWriterFailureIsCountedAndChangesNothing) {
  StorageOptions quick;
  quick.operation_gather = std::chrono::milliseconds(1);
  Storage s(path(), quick);
  const std::string taken = s.begin_operation("SenseStiffness");  // open, stays open
  const std::string before = dry_run(s);
  s.record_operation(taken, "Grasp", 1000, "OK", "", "", "");
  const std::string after = dry_run(s);
  // Not a flush: the writer thread itself meets the failure (no read of the log before it).
  while (s.operation_write_failures() == 0) std::this_thread::yield();
  EXPECT_EQ(s.operation_write_failures(), 1u);
  const auto ops = s.list_operations({}).items;
  ASSERT_EQ(ops.size(), 3u);
  EXPECT_EQ(ops[0].id, after);
  EXPECT_EQ(ops[1].id, before);
  EXPECT_EQ(ops[2].id, taken);
  EXPECT_EQ(ops[2].name, "SenseStiffness");
  EXPECT_FALSE(ops[2].end_unix_ms.has_value());
  const std::string later = dry_run(s);
  EXPECT_EQ(s.list_operations({}).items.at(0).id, later);
  EXPECT_EQ(s.operation_write_failures(), 1u);
}

// With the queue full the caller writes its own row, and its own failure is its error (as any
// synchronous write); the queued rows before it are stored.
TEST_F(OplogDb, ACallersOwnWriteFailureIsThrown) {
  Storage s(path(), no_writer(1));
  const std::string taken = s.begin_operation("SenseStiffness");
  const std::string queued = dry_run(s);
  EXPECT_THROW(s.record_operation(taken, "Grasp", 1000, "OK", "", "", ""), Error);
  EXPECT_EQ(committed_rows(), 2);  // taken and queued
  EXPECT_EQ(s.operation_write_failures(), 0u);
}

}  // namespace
}  // namespace spg::storage
