// Image files through OpenCV's codecs; writes go through QSaveFile.
#include "ImageFile.h"

#include "AtomicFile.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>
#include <iterator>

namespace sorter {

Result<cv::Mat> readImage8Bit(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Result<cv::Mat>::failure(
            path + ": cannot open the file (does it exist and is it readable?)");
    const std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
    if (bytes.empty())
        return Result<cv::Mat>::failure(path + ": the file is empty");
    cv::Mat image;
    try {
        image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
        return Result<cv::Mat>::failure(path + ": not a readable image: " + e.err);
    }
    if (image.empty())
        return Result<cv::Mat>::failure(path +
                                        ": not an image OpenCV can decode (corrupt, truncated or "
                                        "another kind of file)");
    if (image.depth() != CV_8U)
        return Result<cv::Mat>::failure(path + ": the image has " +
                                        std::to_string(8 * image.elemSize1()) +
                                        "-bit samples; an 8-bit image is needed");
    if (image.channels() == 4)
        cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
    else if (image.channels() != 1 && image.channels() != 3)
        return Result<cv::Mat>::failure(path + ": the image has " +
                                        std::to_string(image.channels()) +
                                        " channels; a grey or colour image is needed");
    return Result<cv::Mat>::success(image);
}

Result<cv::Mat> readColorImage(const std::string& path) {
    Result<cv::Mat> image = readImage8Bit(path);
    if (image && image->channels() == 1)
        return Result<cv::Mat>::failure(path +
                                        ": the image has one channel (grey); sorting by colour "
                                        "needs a colour image");
    return image;
}

std::string writeImageAtomically(const std::string& path, const cv::Mat& image) {
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos)
        return "cannot write " + path + ": give the file an image extension such as .png";
    std::vector<uchar> buffer;
    try {
        if (!cv::imencode(path.substr(dot), image, buffer))
            return "cannot write " + path + ": OpenCV cannot encode this image type";
    } catch (const cv::Exception& e) {
        return "cannot write " + path + ": " + e.err;
    }
    return writeFileAtomically(path, std::string(buffer.begin(), buffer.end()));
}

} // namespace sorter
