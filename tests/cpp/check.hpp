#pragma once
// A minimal unit-test harness for the C++ core: TEST(name) registers a case,
// CHECK* macros record failures without stopping the case, and main() (from
// ATSTAR_TEST_MAIN) runs every case and prints a summary. One test executable
// per core unit; ctest runs each of them.

#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace check {

struct Case {
  const char* name;
  std::function<void()> body;
};

inline std::vector<Case>& registry() {
  static std::vector<Case> cases;
  return cases;
}
inline int& failures() {
  static int n = 0;
  return n;
}
inline int& checks() {
  static int n = 0;
  return n;
}

struct Register {
  Register(const char* name, std::function<void()> body) { registry().push_back({name, std::move(body)}); }
};

inline void fail(const char* file, int line, const std::string& what) {
  ++failures();
  std::fprintf(stderr, "%s:%d: FAILED: %s\n", file, line, what.c_str());
}

template <class T>
std::string show(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

inline int run_all() {
  int failed_cases = 0;
  for (const Case& c : registry()) {
    const int before = failures();
    try {
      c.body();
    } catch (const std::exception& e) {
      fail(__FILE__, __LINE__, std::string("unexpected exception in ") + c.name + ": " + e.what());
    }
    const bool ok = failures() == before;
    failed_cases += ok ? 0 : 1;
    std::printf("[%s] %s\n", ok ? "  OK  " : "FAILED", c.name);
  }
  std::printf("%d cases, %d checks, %d failed checks\n", static_cast<int>(registry().size()), checks(), failures());
  return failed_cases == 0 ? 0 : 1;
}

}  // namespace check

#define CHECK_CAT2(a, b) a##b
#define CHECK_CAT(a, b) CHECK_CAT2(a, b)
#define TEST(name)                                                          \
  static void name();                                                       \
  static const ::check::Register CHECK_CAT(check_register_, name)(#name, name); \
  static void name()

#define CHECK(cond)                                                       \
  do {                                                                    \
    ++::check::checks();                                                  \
    if (!(cond)) ::check::fail(__FILE__, __LINE__, "CHECK(" #cond ")");   \
  } while (0)

#define CHECK_EQ(a, b)                                                                              \
  do {                                                                                              \
    ++::check::checks();                                                                            \
    const auto& check_a_ = (a);                                                                     \
    const auto& check_b_ = (b);                                                                     \
    if (!(check_a_ == check_b_))                                                                    \
      ::check::fail(__FILE__, __LINE__,                                                             \
                    "CHECK_EQ(" #a ", " #b "): " + ::check::show(check_a_) + " != " + ::check::show(check_b_)); \
  } while (0)

#define CHECK_NEAR(a, b, tol)                                                                        \
  do {                                                                                               \
    ++::check::checks();                                                                             \
    const double check_a_ = (a), check_b_ = (b);                                                     \
    if (!(std::fabs(check_a_ - check_b_) <= (tol)))                                                  \
      ::check::fail(__FILE__, __LINE__,                                                              \
                    "CHECK_NEAR(" #a ", " #b "): " + ::check::show(check_a_) + " vs " + ::check::show(check_b_)); \
  } while (0)

// CHECK_THROWS(expr, Exception, "substring of what()")
#define CHECK_THROWS(expr, Exception, substring)                                                       \
  do {                                                                                                 \
    ++::check::checks();                                                                               \
    bool check_thrown_ = false;                                                                        \
    try {                                                                                              \
      (void)(expr);                                                                                    \
    } catch (const Exception& check_e_) {                                                              \
      check_thrown_ = true;                                                                            \
      if (std::string(check_e_.what()).find(substring) == std::string::npos)                           \
        ::check::fail(__FILE__, __LINE__, std::string("message of " #expr " lacks '") + (substring) +   \
                                              "': " + check_e_.what());                                 \
    } catch (...) {                                                                                    \
      check_thrown_ = true;                                                                            \
      ::check::fail(__FILE__, __LINE__, "CHECK_THROWS(" #expr "): threw another exception type");      \
    }                                                                                                  \
    if (!check_thrown_) ::check::fail(__FILE__, __LINE__, "CHECK_THROWS(" #expr "): nothing thrown"); \
  } while (0)

#define ATSTAR_TEST_MAIN \
  int main() { return ::check::run_all(); }
