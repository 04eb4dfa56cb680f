<?xml version="1.0"?>
<!-- The camera of ViSP's mbt/cube sequence (visp-images-data), from the tracker
     configuration cube.xml shipped with it: perspective projection without distortion. -->
<root>
  <camera>
    <name>Camera</name>
    <image_width>640</image_width>
    <image_height>480</image_height>
    <model>
      <type>perspectiveProjWithoutDistortion</type>
      <px>547.7367575</px>
      <py>542.0744058</py>
      <u0>338.7036994</u0>
      <v0>234.5083345</v0>
    </model>
  </camera>
</root>
