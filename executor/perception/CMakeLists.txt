# SPDX-License-Identifier: MIT
# rkg_perception: colour/shape segmentation, image features and KLT tracking with OpenCV.
# Depends on rkg_drivers only for the Camera frame types.
find_package(OpenCV REQUIRED COMPONENTS core imgproc video)
add_library(rkg_perception
  perception.cpp
  object_description.cpp
  detail/segmentation.cpp
)
target_link_libraries(rkg_perception PUBLIC rkg_drivers PRIVATE opencv_core opencv_imgproc opencv_video)
