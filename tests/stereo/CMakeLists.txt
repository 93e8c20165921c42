include(rectify.cmake)
