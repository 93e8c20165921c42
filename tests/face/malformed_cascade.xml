<?xml version="1.0"?>
<!-- a cascade cut short: <stages> is never closed -->
<opencv_storage>
<cascade type_id="opencv-cascade-classifier"><stageType>BOOST</stageType>
  <featureType>HAAR</featureType>
  <stages>
</cascade>
</opencv_storage>
