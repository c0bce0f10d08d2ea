// Writing a file so that it is either complete or absent: the bytes go to a temporary file in
// the same folder, which is renamed over the target only once it is complete and flushed.
#pragma once

#include <fstream>
#include <string>

namespace adaseg {

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);  // throws std::runtime_error naming the path
  ~AtomicFile();                                  // removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  void commit();  // flush, close, rename; throws naming the path on any failure

 private:
  std::string path_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace adaseg
