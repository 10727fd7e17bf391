"""The words of the pages, the reports and the robot, in the gettext catalogues of ``locale/``
(read with Babel), and numbers and dates written the way each language writes them."""
