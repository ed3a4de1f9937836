<?xml version="1.0" encoding="UTF-8"?>
<!-- Motion clip types that shared-mime-info (Debian 12) does not know; glTF it knows already. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-bvh">
    <comment>BVH motion capture clip</comment>
    <acronym>BVH</acronym>
    <expanded-acronym>Biovision Hierarchy</expanded-acronym>
    <sub-class-of type="text/plain"/>
    <generic-icon name="x-office-document"/>
    <magic priority="50">
      <match type="string" value="HIERARCHY" offset="0"/>
    </magic>
    <glob pattern="*.bvh"/>
  </mime-type>
  <mime-type type="application/vnd.autodesk.fbx">
    <comment>FBX 3D scene</comment>
    <acronym>FBX</acronym>
    <expanded-acronym>Filmbox</expanded-acronym>
    <generic-icon name="x-office-document"/>
    <magic priority="50">
      <match type="string" value="Kaydara FBX Binary" offset="0"/>
    </magic>
    <glob pattern="*.fbx"/>
  </mime-type>
</mime-info>
