// The audit log (store/audit_log.hpp, http/api_audit.cpp): every submit, cancel, prune and
// backup is recorded with the user, role and status the caller got, refusals included; no
// token ever reaches it; only admin reads it (GET /v1/admin/audit, newest first, paged and
// filtered); and SQLite itself refuses to change or delete a recorded entry.
#include <gtest/gtest.h>

#include "store/audit_log.hpp"
#include "users_server.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

// alice submits, bob reads, root is the admin.
struct AuditedServer : test::UsersServer {
  AuditedServer()
      : UsersServer(test::token_line("alice", "submit", "tok-alice") +
                    test::token_line("bob", "read", "tok-bob") +
                    test::token_line("root", "admin", "tok-root")) {}
  json audit(const std::string& query = "") {
    const HttpResponse r = call("GET", "/v1/admin/audit" + query, "tok-root");
    EXPECT_EQ(r.status, 200) << r.body;
    return json::parse(r.body);
  }
};

json endless_run() {
  return test::long_run_job();
}

TEST(AuditLog, EachActionIsRecordedWithWhoAndWhatTheyWereAnswered) {
  AuditedServer s;
  const HttpResponse submitted = s.call("POST", "/v1/jobs", "tok-alice", endless_run());
  ASSERT_EQ(submitted.status, 202) << submitted.body;
  const std::int64_t job = json::parse(submitted.body)["id"];
  json bad = endless_run();
  bad["scene"]["grains"] = {{"count", -3}};
  EXPECT_EQ(s.call("POST", "/v1/jobs", "tok-alice", bad).status, 422);
  EXPECT_EQ(s.call("POST", "/v1/jobs", "tok-bob", endless_run()).status, 403);
  const std::string cancel = "/v1/jobs/" + std::to_string(job) + "/cancel";
  EXPECT_EQ(s.call("POST", cancel, "tok-bob").status, 403);
  EXPECT_EQ(s.call("POST", cancel, "tok-root").status, 200);
  EXPECT_EQ(
      s.call("POST", "/v1/admin/prune", "tok-alice", {{"samples_older_than_seconds", 0}}).status,
      403);
  EXPECT_EQ(
      s.call("POST", "/v1/admin/prune", "tok-root", {{"samples_older_than_seconds", 0}}).status,
      200);
  const HttpResponse backup = s.call("POST", "/v1/admin/backup", "tok-root");
  ASSERT_EQ(backup.status, 200) << backup.body;
  // Reads are not audited.
  EXPECT_EQ(s.call("GET", "/v1/jobs/" + std::to_string(job), "tok-bob").status, 200);

  const json entries = s.audit()["entries"];
  ASSERT_EQ(entries.size(), 8u) << entries.dump(1);
  // Newest first: reversed, they are in the order done.
  struct Expected {
    const char *user, *role, *action;
    int status;
  };
  const Expected want[] = {
      {"alice", "submit", "submit", 202}, {"alice", "submit", "submit", 422},
      {"bob", "read", "submit", 403},     {"bob", "read", "cancel", 403},
      {"root", "admin", "cancel", 200},   {"alice", "submit", "prune", 403},
      {"root", "admin", "prune", 200},    {"root", "admin", "backup", 200},
  };
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const json& e = entries[entries.size() - 1 - i];
    EXPECT_EQ(e["user"], want[i].user) << i;
    EXPECT_EQ(e["role"], want[i].role) << i;
    EXPECT_EQ(e["action"], want[i].action) << i;
    EXPECT_EQ(e["status"], want[i].status) << i;
    EXPECT_FALSE(e["time"].get<std::string>().empty());
  }
  const json first = entries[7], refused = entries[6], cancelled = entries[3];
  EXPECT_EQ(first["target"], "job " + std::to_string(job));
  EXPECT_EQ(first["detail"]["kind"], "run");
  EXPECT_EQ(first["detail"]["runs_planned"], 1);
  // A refusal says why, as the caller was told: the field and its value.
  EXPECT_NE(refused["detail"]["error"].get<std::string>().find("grains.count"), std::string::npos)
      << refused.dump();
  EXPECT_EQ(cancelled["target"], "job " + std::to_string(job));
  EXPECT_EQ(cancelled["detail"]["owner"], "alice");
  EXPECT_EQ(entries[1]["detail"]["samples_older_than_seconds"], 0);
  EXPECT_TRUE(entries[1]["detail"].contains("samples"));
  EXPECT_GT(entries[0]["detail"]["bytes"].get<std::int64_t>(), 0);
  // No token, in any form, is stored.
  const std::string all = entries.dump();
  for (const char* secret : {"tok-alice", "tok-bob", "tok-root"}) {
    EXPECT_EQ(all.find(secret), std::string::npos) << secret;
    EXPECT_EQ(all.find(sha256_hex(secret)), std::string::npos) << secret;
  }
}

TEST(AuditLog, OnlyAnAdminReadsItPagedAndFiltered) {
  AuditedServer s;
  for (int i = 0; i < 5; ++i)
    ASSERT_EQ(s.call("POST", "/v1/jobs", "tok-alice", endless_run()).status, 202);
  ASSERT_EQ(s.call("POST", "/v1/jobs", "tok-bob", endless_run()).status, 403);
  const HttpResponse alice = s.call("GET", "/v1/admin/audit", "tok-alice");
  EXPECT_EQ(alice.status, 403);
  EXPECT_NE(alice.body.find("needs the admin role; alice has submit"), std::string::npos);

  const json page1 = s.audit("?limit=4");
  ASSERT_EQ(page1["entries"].size(), 4u);
  ASSERT_TRUE(page1["next"].is_string());
  const json page2 =
      s.audit(page1["next"].get<std::string>().substr(std::string("/v1/admin/audit").size()));
  ASSERT_EQ(page2["entries"].size(), 2u);
  EXPECT_TRUE(page2["next"].is_null());
  EXPECT_LT(page2["entries"][0]["id"], page1["entries"][3]["id"]);
  const json bobs = s.audit("?user=bob");
  ASSERT_EQ(bobs["entries"].size(), 1u);
  EXPECT_EQ(bobs["entries"][0]["status"], 403);
  EXPECT_EQ(s.audit("?action=cancel")["entries"].size(), 0u);

  const HttpResponse wrong =
      s.call("GET", "/v1/admin/audit?action=delete&limit=0&since=1", "tok-root");
  EXPECT_EQ(wrong.status, 422);
  for (const char* named : {"action", "\\\"delete\\\"", "limit", "since"})
    EXPECT_NE(wrong.body.find(named), std::string::npos) << named << " in " << wrong.body;
}

TEST(AuditLog, ARecordedEntryCannotBeChangedOrDeleted) {
  test::TempDatabase tmp;
  Database db(tmp.path());
  AuditLog log(db);
  const std::int64_t id = log.append({0, "", "alice", "submit", "submit", "job 1", 202, "{}"});
  EXPECT_GT(id, 0);
  EXPECT_THROW(db.write([&](Connection& c) {
    c.execute("UPDATE audit_log SET user = 'mallory' WHERE id = ?", id);
  }),
               SQLite::Exception);
  EXPECT_THROW(db.write([&](Connection& c) { c.execute("DELETE FROM audit_log"); }),
               SQLite::Exception);
  const auto entries = log.entries({});
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].user, "alice");
  EXPECT_EQ(entries[0].target, "job 1");
}

TEST(AuditLog, WithoutTokensTheLocalAdminIsRecorded) {
  test::TempDatabase tmp;
  Database db(tmp.path());
  JobStore jobs(db);
  SeriesStore series(db);
  JobService service(jobs, series, pool_executor(1));
  ApiHandler api(service, jobs, series, db, ApiInfo{"test", tmp.path()});
  ASSERT_EQ(test::api_call(api, "POST", "/v1/jobs", "", endless_run()).status, 202);
  const auto entries = AuditLog(db).entries({});
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].user, "local");
  EXPECT_EQ(entries[0].role, "admin");
}

}  // namespace
}  // namespace granlab::daemon
