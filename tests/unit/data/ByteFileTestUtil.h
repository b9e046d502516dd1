#pragma once
// Whole files as bytes, and little-endian fields read or overwritten at an offset: what the
// binary-format tests (the star octree's) use to damage a good file one field at a time.

#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace nebula::test {

inline std::vector<char> readBytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

inline void writeBytes(const std::string& path, const std::vector<char>& bytes)
{
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

template <typename T>
void poke(std::vector<char>& bytes, size_t offset, T value)
{
    std::memcpy(bytes.data() + offset, &value, sizeof value);
}

template <typename T>
T peek(const std::vector<char>& bytes, size_t offset)
{
    T v;
    std::memcpy(&v, bytes.data() + offset, sizeof v);
    return v;
}

}  // namespace nebula::test
