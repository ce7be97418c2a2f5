<?xml version="1.0" encoding="UTF-8"?>
<!-- The Rotafold project file (docs/file-format.md): JSON whose "format" member is "rotafold-project". -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-rotafold-project">
    <comment>Rotafold project</comment>
    <sub-class-of type="application/json"/>
    <generic-icon name="org.rotafold.Rotafold"/>
    <glob pattern="*.rfold"/>
  </mime-type>
</mime-info>
