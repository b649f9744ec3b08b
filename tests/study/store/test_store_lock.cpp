// One runner per store: a second StoreLock on the same file is refused while the first process
// holds it, with a message naming the holder; once the holder is SIGKILLed the lock is free again.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "study/store/lock.hpp"

namespace fs = std::filesystem;
using namespace talus;

namespace {
// Forks the first runner: it takes the lock (and the folder's, when one is given), writes 'y' on the pipe
// when it holds all it took ('n' when it missed the folder's), and waits to be killed. Returns its pid (-1 if
// the fork failed) and what it wrote (0 if it wrote nothing).
pid_t fork_holder(const std::string& lock, const std::string& store, const std::string& folder, char& said) {
  said = 0;
  int ready[2];
  if (::pipe(ready) != 0) return -1;
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(ready[0]);
    try {
      StoreLock held(lock, store, folder);
      const char ok = folder.empty() || held.holds_folder() ? 'y' : 'n';
      if (::write(ready[1], &ok, 1) != 1) ::_exit(3);
      while (true) ::pause();
    } catch (...) {
      ::_exit(2);
    }
  }
  ::close(ready[1]);
  if (child > 0 && ::read(ready[0], &said, 1) != 1) said = 0;
  ::close(ready[0]);
  return child;
}
}  // namespace

TEST(StoreLock, SecondRunnerRefusedUntilFirstIsKilled) {
  fs::path d = fs::temp_directory_path() / ("talus_test_lock_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string lock = (d / "x.lock").string(), store = (d / "x.h5").string();
  EXPECT_FALSE(lock_is_held(lock));

  char ok = 0;
  const pid_t child = fork_holder(lock, store, "", ok);  // the first runner
  ASSERT_GE(child, 0);
  ASSERT_EQ(ok, 'y');

  EXPECT_TRUE(lock_is_held(lock));
  EXPECT_NE(lock_holder(lock).find("pid " + std::to_string(child)), std::string::npos) << lock_holder(lock);
  try {
    StoreLock second(lock, store);
    ADD_FAILURE() << "a second runner got the lock";
  } catch (const LockBusy& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("is in use by another `talus run`"), std::string::npos) << m;
    EXPECT_NE(m.find(store), std::string::npos) << m;
    EXPECT_NE(m.find("pid " + std::to_string(child)), std::string::npos) << m;
  }

  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(lock_is_held(lock));
  {
    StoreLock again(lock, store);  // no exception: the kernel released the dead holder's lock
    EXPECT_TRUE(lock_is_held(lock));
  }
  EXPECT_FALSE(lock_is_held(lock));
  fs::remove_all(d);
}

TEST(StoreLock, DeletingTheLockFileDoesNotLetASecondRunnerIn) {
  // The runner also locks the store's folder, which cannot be deleted without its run files: a second
  // runner that finds the lock file gone (and makes a new one) is still refused.
  fs::path d = fs::temp_directory_path() / ("talus_test_lock_deleted_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string lock = (d / "x.lock").string(), store = (d / "x.h5").string(), folder = (d / "x.d").string();

  char ok = 0;
  const pid_t child = fork_holder(lock, store, folder, ok);
  ASSERT_GE(child, 0);
  ASSERT_EQ(ok, 'y') << "the folder lock was not taken";

  ASSERT_EQ(::unlink(lock.c_str()), 0);
  EXPECT_TRUE(lock_is_held(lock, folder));
  try {
    StoreLock second(lock, store, folder);
    ADD_FAILURE() << "a second runner got the store after its lock file was deleted";
  } catch (const LockBusy& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("is in use by another `talus run`"), std::string::npos) << m;
    EXPECT_NE(m.find("lock file was removed"), std::string::npos) << m;
  }

  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_FALSE(lock_is_held(lock, folder));
  {
    StoreLock again(lock, store, folder);  // the kernel released both of the dead holder's locks
    EXPECT_TRUE(lock_is_held(lock, folder));
    ::unlink(lock.c_str());
    again.refresh();  // a holder whose lock file was removed makes it again, with its name in it
    EXPECT_NE(lock_holder(lock).find("pid " + std::to_string(::getpid())), std::string::npos) << lock_holder(lock);
  }
  fs::remove_all(d);
}
