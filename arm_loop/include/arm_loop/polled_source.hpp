#pragma once
// A file descriptor the event loop polls for another object that reads it, told when poll() saw it readable so
// that it need not poll it again (the LCM bus). The loop knows only this, not what stands behind it.

namespace arm {

class PolledSource {
 public:
  virtual int fileno() const = 0;
  virtual void markReadable() = 0;

 protected:
  ~PolledSource() = default;
};

}  // namespace arm
