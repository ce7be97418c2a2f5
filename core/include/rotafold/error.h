#pragma once
// Typed errors of the Rotafold core. Every message says what is wrong and what to do about it.

#include <stdexcept>
#include <string>

namespace rotafold {

// Base of every error the core throws on purpose.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A parameter outside its valid range (N < 3, NaN, a zero length, ...).
class InvalidInputError : public Error {
public:
    using Error::Error;
};

// A geometric construction that cannot be carried out (a crease that never reaches the rim, ...).
class GeometryError : public Error {
public:
    using Error::Error;
};

// Long work stopped because its caller asked it to (a Cancel button); nothing was produced.
class CancelledError : public Error {
public:
    CancelledError() : Error("cancelled") {}
};

// A file that cannot be read or does not follow its format. `field` is a JSON-pointer-like
// path to the offending field ("/key_frames/2/fold_angle_rad"), empty when not applicable.
class FileFormatError : public Error {
public:
    FileFormatError(std::string source, std::string field, const std::string& message);
    const std::string& source() const { return m_source; }
    const std::string& field() const { return m_field; }

private:
    std::string m_source;
    std::string m_field;
};

// A number as a message shows it: the shortest form that reads back (0.1, 1e-06, 42).
std::string formatNumber(double value);

namespace detail {
[[noreturn]] void assertionFailed(const char* condition, const char* file, int line,
                                  const std::string& message);
}

}  // namespace rotafold

// Checks an internal invariant; throws rotafold::Error with file:line when it does not hold.
#define ROTAFOLD_ASSERT(condition, message)                                                 \
    do {                                                                                    \
        if (!(condition)) {                                                                 \
            ::rotafold::detail::assertionFailed(#condition, __FILE__, __LINE__, (message)); \
        }                                                                                   \
    } while (false)
