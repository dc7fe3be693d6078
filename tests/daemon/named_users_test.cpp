// Named users and roles (http/access_list.hpp, docs/security.md): a token file of
// `NAME ROLE sha256:HEX` lines; jobs keep who submitted them; read may only read, submit
// submits and cancels its own, admin everything; a cancel of another's job is refused with 403
// naming its owner; a bare token on the first line is one admin, as before; the file holds no
// token and a new line works without a restart; a malformed line is refused naming it.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "http/access_list.hpp"
#include "scene/sha256.hpp"
#include "users_server.hpp"

namespace granlab::daemon {
namespace {

using nlohmann::json;

using test::UsersServer;

TEST(NamedUsers, RolesOwnersAndTheRefusalThatNamesTheOwner) {
  UsersServer s("# the lab's tokens\n" + test::token_line("alice", "submit", "tok-a") +
                test::token_line("bob", "read", "tok-b") +
                test::token_line("carol", "submit", "tok-c") +
                test::token_line("dana", "admin", "tok-d"));
  const HttpResponse a = s.call("POST", "/v1/jobs", "tok-a", test::long_run_job());
  ASSERT_EQ(a.status, 202) << a.body;
  const std::int64_t job = json::parse(a.body)["id"];
  EXPECT_EQ(json::parse(a.body)["owner"], "alice");
  EXPECT_EQ(s.jobs.job(job)->owner, "alice");
  // bob reads, and only reads.
  EXPECT_EQ(s.call("GET", "/v1/jobs/" + std::to_string(job), "tok-b").status, 200);
  const HttpResponse bob = s.call("POST", "/v1/jobs", "tok-b", test::long_run_job());
  EXPECT_EQ(bob.status, 403);
  EXPECT_NE(bob.body.find("needs the submit role; bob has read"), std::string::npos) << bob.body;
  // carol may not cancel alice's job, and is told whose it is.
  const HttpResponse carol = s.call("POST", "/v1/jobs/" + std::to_string(job) + "/cancel", "tok-c");
  EXPECT_EQ(carol.status, 403);
  EXPECT_NE(carol.body.find("alice's"), std::string::npos) << carol.body;
  EXPECT_NE(carol.body.find("admin role"), std::string::npos) << carol.body;
  EXPECT_FALSE(is_terminal(s.jobs.job(job)->state));
  // The jobs of one user; --mine is the caller's own.
  const json alices = json::parse(s.call("GET", "/v1/jobs?mine=true", "tok-a").body);
  ASSERT_EQ(alices["jobs"].size(), 1u);
  EXPECT_TRUE(json::parse(s.call("GET", "/v1/jobs?mine=true", "tok-c").body)["jobs"].empty());
  EXPECT_EQ(json::parse(s.call("GET", "/v1/jobs?owner=alice", "tok-b").body)["jobs"].size(), 1u);
  // Admin-only: a submitter may not back up or prune; the admin may cancel anyone's job.
  EXPECT_EQ(s.call("POST", "/v1/admin/prune", "tok-a", {{"samples_older_than_seconds", 0}}).status,
            403);
  EXPECT_EQ(s.call("POST", "/v1/admin/backup", "tok-c").status, 403);
  EXPECT_EQ(s.call("POST", "/v1/jobs/" + std::to_string(job) + "/cancel", "tok-d").status, 200);
  // Her own she may cancel.
  const std::int64_t own =
      json::parse(s.call("POST", "/v1/jobs", "tok-c", test::long_run_job()).body)["id"];
  EXPECT_EQ(s.call("POST", "/v1/jobs/" + std::to_string(own) + "/cancel", "tok-c").status, 200);
}

TEST(NamedUsers, TheFileHoldsNoTokenANewLineNeedsNoRestartAndABareTokenIsTheAdmin) {
  UsersServer s("lab-secret\n");  // the single-token configuration
  EXPECT_EQ(s.call("POST", "/v1/admin/backup", "lab-secret").status, 200);
  // A file written by --add-token: the token is printed, its hash stored.
  const auto [entry, token] = new_token_line("erin", Role::submit);
  EXPECT_EQ(entry.find(token), std::string::npos) << "the line holds the hash, not the token";
  EXPECT_EQ(token.size(), 32u);
  EXPECT_EQ(s.call("GET", "/v1/jobs", token).status, 401);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // looked at once a second
  s.write("lab-secret\n" + entry + "\n");
  EXPECT_EQ(s.call("GET", "/v1/jobs", token).status, 200) << "read again without a restart";
  EXPECT_EQ(s.call("POST", "/v1/admin/backup", token).status, 403);
  // Revoked: her line goes, her token with it.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  s.write("lab-secret\n");
  EXPECT_EQ(s.call("GET", "/v1/jobs", token).status, 401);
  // A broken edit keeps the tokens in force (and is logged), it does not lock everyone out.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  s.write("lab-secret\nfrank superuser sha256:00\n");
  EXPECT_EQ(s.call("GET", "/v1/jobs", "lab-secret").status, 200);
}

TEST(NamedUsers, AMalformedLineIsRefusedNamingItNeverItsToken) {
  const auto refusal = [](const std::string& text) {
    try {
      parse_token_list(text, "/etc/granlab/tokens");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string hash = sha256_hex("x");
  EXPECT_NE(refusal("a submit sha256:" + hash + "\nb chief sha256:" + hash + "\n")
                .find("line 2: the role \"chief\" is not one of \"read\", \"submit\", \"admin\""),
            std::string::npos);
  EXPECT_NE(refusal("a submit my-plain-token\n").find("line 1: the third word is not sha256:"),
            std::string::npos);
  EXPECT_EQ(refusal("a submit my-plain-token\n").find("my-plain-token"), std::string::npos);
  EXPECT_NE(refusal("a read sha256:" + hash + "\na admin sha256:" + hash + "\n").find("twice"),
            std::string::npos);
  EXPECT_NE(refusal("# only a comment\n").find("holds no token"), std::string::npos);
  const auto list = parse_token_list("# tokens\nops admin sha256:" + hash + "\n", "t");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].name, "ops");
  EXPECT_EQ(list[0].role, Role::admin);
}

}  // namespace
}  // namespace granlab::daemon
