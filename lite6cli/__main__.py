from lite6cli.cli import main

main()
