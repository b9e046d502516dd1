// The viewer's watch on its scene file (scene/SceneFileWatch.h): an edit is taken once, after
// its time and size held for an interval; a touch, a missing file or unchanged text is no change.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "scene/SceneFileWatch.h"

namespace nebula {
namespace {

namespace fs = std::filesystem;
using Clock = SceneFileWatch::Clock;

class SceneFileWatchTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        path = fs::temp_directory_path() /
               (std::string("scene_file_watch_") +
                ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".toml");
        write("[render]\nexposure = 0.0\n");
    }
    void TearDown() override { fs::remove(path); }

    // Writes the text and moves the file's time forward, so that two writes in one clock tick
    // of the file system still differ in time.
    void write(const std::string& text)
    {
        std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
        fs::last_write_time(path, fs::file_time_type::clock::now() + std::chrono::seconds(++ticks));
    }

    fs::path path;
    int ticks = 0;
    Clock::time_point now = Clock::now();
    Clock::time_point later() { return now += std::chrono::milliseconds(300); }
};

TEST_F(SceneFileWatchTest, AnEditIsTakenOnceAfterItHeld)
{
    SceneFileWatch watch(path.string(), "[render]\nexposure = 0.0\n");
    EXPECT_FALSE(watch.poll(later()));  // unchanged
    write("[render]\nexposure = 1.0\n");
    EXPECT_FALSE(watch.poll(later()));  // seen changing: not read yet
    const std::optional<std::string> text = watch.poll(later());
    ASSERT_TRUE(text);
    EXPECT_EQ(*text, "[render]\nexposure = 1.0\n");
    EXPECT_FALSE(watch.poll(later()));  // taken once
    EXPECT_FALSE(watch.poll(later()));
}

TEST_F(SceneFileWatchTest, NotReadWithinTheInterval)
{
    SceneFileWatch watch(path.string(), "[render]\nexposure = 0.0\n");
    write("[render]\nexposure = 2.0\n");
    EXPECT_FALSE(watch.poll(later()));
    EXPECT_FALSE(watch.poll(now + std::chrono::milliseconds(100)));  // too soon to look again
    EXPECT_TRUE(watch.poll(later()));
}

TEST_F(SceneFileWatchTest, AFileStillBeingWrittenIsReadWhenItStops)
{
    SceneFileWatch watch(path.string(), "[render]\nexposure = 0.0\n");
    write("[render]\n");
    EXPECT_FALSE(watch.poll(later()));
    write("[render]\nexposure = 3.0\n");  // changed again before it held
    EXPECT_FALSE(watch.poll(later()));
    const std::optional<std::string> text = watch.poll(later());
    ASSERT_TRUE(text);
    EXPECT_EQ(*text, "[render]\nexposure = 3.0\n");
}

TEST_F(SceneFileWatchTest, ATouchOrTheSameTextIsNoChange)
{
    SceneFileWatch watch(path.string(), "[render]\nexposure = 0.0\n");
    write("[render]\nexposure = 0.0\n");  // saved unchanged: a new time, the same text
    EXPECT_FALSE(watch.poll(later()));
    EXPECT_FALSE(watch.poll(later()));
    EXPECT_FALSE(watch.poll(later()));
}

TEST_F(SceneFileWatchTest, AMissingFileIsNoChangeUntilItIsBack)
{
    SceneFileWatch watch(path.string(), "[render]\nexposure = 0.0\n");
    fs::remove(path);
    EXPECT_FALSE(watch.poll(later()));
    EXPECT_FALSE(watch.poll(later()));
    write("[render]\nexposure = -1.0\n");
    EXPECT_FALSE(watch.poll(later()));
    const std::optional<std::string> text = watch.poll(later());
    ASSERT_TRUE(text);
    EXPECT_EQ(*text, "[render]\nexposure = -1.0\n");
}

TEST_F(SceneFileWatchTest, TakeReadsTheTextNowAndThenPollSeesNoChange)
{
    SceneFileWatch watch(path.string(), "something else");
    EXPECT_EQ(watch.take(), "[render]\nexposure = 0.0\n");
    EXPECT_FALSE(watch.poll(later()));
    EXPECT_FALSE(watch.poll(later()));
    fs::remove(path);
    EXPECT_EQ(watch.take(), "");  // the loader says the file is missing
}

// A FIFO (or a folder) put where the scene was is never opened: opening a FIFO blocks until a
// writer comes, and the viewer must not hang. poll() sees no change; take() gives "" at once,
// which the loader refuses with its message.
TEST_F(SceneFileWatchTest, ASpecialFileIsNeverOpened)
{
    SceneFileWatch watch(path.string(), "[render]\nexposure = 0.0\n");
    fs::remove(path);
    ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
    EXPECT_FALSE(watch.poll(later()));
    EXPECT_FALSE(watch.poll(later()));
    EXPECT_EQ(watch.take(), "");
    fs::remove(path);
    fs::create_directory(path);
    EXPECT_FALSE(watch.poll(later()));
    EXPECT_FALSE(watch.poll(later()));
    EXPECT_EQ(watch.take(), "");
    fs::remove(path);
}

}  // namespace
}  // namespace nebula
