, leader path
name: x
