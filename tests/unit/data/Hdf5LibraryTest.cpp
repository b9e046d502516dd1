// The one check of whether HDF5 may be entered from several threads, and what follows from it.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <iostream>

#include "data/Hdf5Library.h"

using namespace nebula;

TEST(Hdf5Library, ThreadSafetyIsCheckedOnceAndDecidesTheSerialisation)
{
    hbool_t safe = false;
    ASSERT_GE(H5is_library_threadsafe(&safe), 0);
    EXPECT_EQ(hdf5LibraryIsThreadSafe(), bool(safe));
    EXPECT_EQ(hdf5CallsSerialised(), !hdf5LibraryIsThreadSafe());
    std::cout << "[Hdf5Library] libhdf5 " << H5_VERS_MAJOR << '.' << H5_VERS_MINOR << '.'
              << H5_VERS_RELEASE
              << (hdf5LibraryIsThreadSafe() ? " is thread-safe: HDF5 calls run concurrently\n"
                                            : " is not thread-safe: HDF5 calls are serialised\n");
}

// Debian's libhdf5 (the one tools/install-deps installs) is built with --enable-threadsafe, so
// there the readers run concurrently; a build without it (no H5_HAVE_THREADSAFE) is serialised.
TEST(Hdf5Library, AThreadSafeBuildIsReportedThreadSafe)
{
#ifdef H5_HAVE_THREADSAFE
    EXPECT_TRUE(hdf5LibraryIsThreadSafe());
    EXPECT_FALSE(hdf5CallsSerialised());
#else
    GTEST_SKIP() << "libhdf5 built without thread safety: its calls are serialised";
#endif
}
