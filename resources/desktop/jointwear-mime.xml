<?xml version="1.0" encoding="UTF-8"?>
<!-- The project file type: an SQLite database with the extension .jwdb. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-jointwear-project">
    <comment>JointWear project</comment>
    <sub-class-of type="application/vnd.sqlite3"/>
    <generic-icon name="jointwear"/>
    <glob pattern="*.jwdb"/>
  </mime-type>
</mime-info>
