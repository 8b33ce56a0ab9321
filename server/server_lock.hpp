#pragma once
// One `hvi serve` per database file. The server requeues every item left running in the queue when
// it starts; that is only right when no other live server owns one, and this lock says so. The
// kernel drops it when the process dies, however it dies (kill -9 included), so a restart after a
// crash takes it at once.
#include <string>

namespace hvi::server {

class ServerLock {
 public:
  // Locks "<db_path>.serve-lock" (created if absent); throws std::runtime_error naming the file when
  // another process holds it.
  explicit ServerLock(const std::string& db_path);
  ~ServerLock();
  ServerLock(const ServerLock&) = delete;
  ServerLock& operator=(const ServerLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace hvi::server
