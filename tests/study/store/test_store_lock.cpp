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

TEST(StoreLock, SecondRunnerRefusedUntilFirstIsKilled) {
  fs::path d = fs::temp_directory_path() / ("talus_test_lock_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string lock = (d / "x.lock").string(), store = (d / "x.h5").string();
  EXPECT_FALSE(lock_is_held(lock));

  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the first runner: takes the lock and waits to be killed
    ::close(ready[0]);
    try {
      StoreLock held(lock, store);
      char ok = 'y';
      if (::write(ready[1], &ok, 1) != 1) ::_exit(3);
      while (true) ::pause();
    } catch (...) {
      ::_exit(2);
    }
  }
  ::close(ready[1]);
  char ok = 0;
  ASSERT_EQ(::read(ready[0], &ok, 1), 1);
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

  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    try {
      StoreLock held(lock, store, folder);
      char ok = held.holds_folder() ? 'y' : 'n';
      if (::write(ready[1], &ok, 1) != 1) ::_exit(3);
      while (true) ::pause();
    } catch (...) {
      ::_exit(2);
    }
  }
  ::close(ready[1]);
  char ok = 0;
  ASSERT_EQ(::read(ready[0], &ok, 1), 1);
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
