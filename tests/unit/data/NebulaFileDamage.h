#pragma once
// Shared by the nebula-file tests: damaging a valid file in place through the HDF5 API, and the
// check that a damaged file is rejected with a message naming the file and what is wrong.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <string>

#include "data/NebulaFile.h"

namespace nebula::test {

// Opens `path` for writing, applies `damage(file id)`, closes it; returns `path`.
template <class Damage>
std::string damageInPlace(const std::string& path, Damage damage)
{
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(file, 0) << path;
    damage(file);
    H5Fclose(file);
    return path;
}

// Rewrites the root attribute format_version.
inline void setFormatVersion(hid_t file, long long version)
{
    const hid_t attribute = H5Aopen(file, "format_version", H5P_DEFAULT);
    H5Awrite(attribute, H5T_NATIVE_LLONG, &version);
    H5Aclose(attribute);
}

// readNebulaFile refuses `path`: the message names the file and contains `fragment`, and no
// level is loaded.
inline void expectRejected(const std::string& path, const std::string& fragment)
{
    const NebulaFileReadResult read = readNebulaFile(path);
    ASSERT_FALSE(read.ok()) << path;
    EXPECT_NE(read.error.find(path), std::string::npos) << read.error;  // names the file
    EXPECT_NE(read.error.find(fragment), std::string::npos) << read.error;
    EXPECT_TRUE(read.volume.levels.empty()) << path;
}

}  // namespace nebula::test
