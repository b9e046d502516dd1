// The per-frame camera file ([flight] camera_file, what `nebula flight export` writes).
#include "FuzzTarget.h"
#include "scene/CameraPathFile.h"

NEBULA_FUZZ_TARGET(camera_path)
{
    const nebula::fuzz::InputFile file("camera_path", data, size, ".csv");
    (void)nebula::readCameraPathFile(file.path);
    return 0;
}
