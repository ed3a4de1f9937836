#pragma once
// The one error type every layer can name, and a small Result<T> (std::expected arrives with C++23).

#include <cassert>
#include <filesystem>
#include <string>
#include <utility>
#include <variant>

namespace ms {

struct Error {
    enum class Kind { Io, Parse, Unsupported, Model, Cancelled, Usage };
    Kind kind = Kind::Io;
    std::string message; // one sentence, no file prefix
    std::filesystem::path file; // empty when not about a file
    int line = 0; // 1-based; 0 when unknown
    int column = 0; // 1-based; 0 when unknown
};

// "walk.bvh:12:5: expected ..." (drops the parts that are unknown).
std::string toDisplayString(const Error& error);

template <class T> class [[nodiscard]] Result
{
public:
    Result(T value)
        : m_value(std::move(value))
    { } // NOLINT(google-explicit-constructor)
    Result(Error error)
        : m_value(std::move(error))
    { } // NOLINT(google-explicit-constructor)

    bool ok() const { return m_value.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() &
    {
        assert(ok() && "value() on a failed Result");
        return std::get<0>(m_value);
    }
    const T& value() const&
    {
        assert(ok() && "value() on a failed Result");
        return std::get<0>(m_value);
    }
    T&& value() &&
    {
        assert(ok() && "value() on a failed Result");
        return std::get<0>(std::move(m_value));
    }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const
    {
        assert(!ok() && "error() on a successful Result");
        return std::get<1>(m_value);
    }

private:
    std::variant<T, Error> m_value;
};

struct Ok {
};
using Status = Result<Ok>;

inline Error makeError(
    Error::Kind kind, std::string message, std::filesystem::path file = {}, int line = 0, int column = 0)
{
    return Error { kind, std::move(message), std::move(file), line, column };
}

} // namespace ms
